use std::sync::Arc;

use super::WheelsetContactFn;
use super::adapters::{QuasiStaticNormalFn, cbrt_fast};
use super::layout::{NIN, NOUT, Rows, input, output};
use crate::contact::columns::TableColumns;
use crate::contact::creep_force::ContactMechanics;
use crate::contact::hertz::Material;
use crate::expr::ExternalFn;

use super::*;

#[test]
fn quasi_static_loads_balance_the_vertical_load_and_have_exact_derivatives() {
    let f = QuasiStaticNormalFn;
    let x = [110e3, 2e-5, -3e-5, 9e10, 8e10, 0.999, 0.998];
    let mut out = [0.0; 2];
    let mut jac = [0.0; 14];
    f.eval(&x, &mut out, Some(&mut jac));
    let total = x[5] * out[0] + x[6] * out[1];
    assert!((total - x[0]).abs() < 1e-9 * x[0], "{total}");
    assert!(
        out[0] > out[1],
        "the left wheel (larger approach offset, stiffer) carries more"
    );
    for m in 0..7 {
        let h = 1e-6 * x[m].abs().max(1e-9);
        let mut xp = x;
        let mut xm = x;
        xp[m] += h;
        xm[m] -= h;
        let mut op = [0.0; 2];
        let mut om = [0.0; 2];
        f.eval(&xp, &mut op, None);
        f.eval(&xm, &mut om, None);
        for i in 0..2 {
            let fd = (op[i] - om[i]) / (2.0 * h);
            let exact = jac[i * 7 + m];
            assert!(
                (fd - exact).abs() <= 1e-5 * fd.abs().max(exact.abs()).max(1e-3),
                "∂N{i}/∂x{m}: {exact} vs {fd}"
            );
        }
    }
}

/// The kernel on the S1002 / 54E1 table of the contact-table tests, with SHE creep.
fn kernel(elastic: bool, normal_damping: f64) -> WheelsetContactFn {
    use crate::contact::creep_force::CreepLaw;
    use crate::contact::geometry::{ContactGeometry, ContactSetup};
    use crate::contact::table::{ContactTable, LateralGrid};
    let setup = ContactSetup::s1002_on_54e1_1in20();
    let g = ContactGeometry::new(&setup).unwrap();
    let table =
        ContactTable::compute(&g, &LateralGrid::new(-0.007, 0.007, 0.0005).unwrap()).unwrap();
    let material = Material::steel();
    WheelsetContactFn {
        columns: TableColumns::new(&table),
        mechanics: Arc::new(ContactMechanics::new(CreepLaw::ShenHedrickElkins, material)),
        material,
        friction: 0.4,
        creep_scale: 1.0,
        elastic,
        creep_forces: true,
        normal_damping,
        speed: 30.0,
        spin: 30.0 / 0.445,
        varying: [true; NIN],
    }
}

#[test]
fn wheelset_contact_jacobian_matches_central_differences() {
    // on the tread, 2.3 mm off centre, moving: every creepage non-zero, partly saturated
    let mut x = [0.0; NIN];
    x[input::Y] = 2.3e-3;
    x[input::YAW] = 1.5e-3;
    x[input::Y_DOT] = 0.05;
    x[input::Z_DOT] = 0.01;
    x[input::ROLL_DOT] = 0.02;
    x[input::X_DOT] = 0.003;
    x[input::PITCH_DOT] = -0.4;
    x[input::YAW_DOT] = 0.03;
    for (elastic, damping) in [(false, 0.0), (true, 0.0), (true, 2e5)] {
        let f = kernel(elastic, damping);
        let mut x = x;
        // rolled by 10 µrad from the table's roll at y (both wheels stay loaded), and for
        // the elastic contact lowered by 0.1 mm from the table's height
        let mut o = [0.0; NOUT];
        f.eval(&x, &mut o, None);
        x[input::ROLL] = o[output::ROLL_TABLE] + 1e-5;
        if elastic {
            x[input::Z] = o[output::Z_TABLE] - 1.1e-4;
        } else {
            x[input::LOAD] = 110e3;
        }
        let mut out = [0.0; NOUT];
        let mut jac = vec![0.0; NOUT * NIN];
        f.eval(&x, &mut out, Some(&mut jac));
        let mut value_only = [0.0; NOUT];
        f.eval(&x, &mut value_only, None);
        for k in 0..NOUT {
            assert!(
                (out[k] - value_only[k]).abs() <= 1e-12 * out[k].abs(),
                "output {k}: {} with derivatives, {} without",
                out[k],
                value_only[k]
            );
        }
        // with fewer varying inputs (the narrower gradient), the same partials
        let mut narrow = kernel(elastic, damping);
        for i in [input::X_DOT, input::PITCH_DOT, input::LOAD, input::Z] {
            narrow.varying[i] = false;
        }
        let (mut out_n, mut jac_n) = ([0.0; NOUT], vec![0.0; NOUT * NIN]);
        narrow.eval_generic(&x, &mut out_n, Some(&mut jac_n));
        f.eval_generic(&x, &mut out, Some(&mut jac));
        for k in 0..NOUT {
            assert_eq!(out_n[k], out[k], "output {k}");
            for m in 0..NIN {
                let (a, b) = (jac_n[k * NIN + m], jac[k * NIN + m]);
                if narrow.varying[m] {
                    assert!((a - b).abs() <= 1e-12 * b.abs(), "∂{k}/∂{m}: {a} vs {b}");
                } else {
                    assert_eq!(a, 0.0);
                }
            }
        }
        let n_left = out[wheel_output(0, "N")];
        assert!(n_left > 20e3, "loaded: {n_left}");
        for m in 0..NIN {
            let h = if m <= input::YAW { 1e-8 } else { 1e-6 };
            let (mut xp, mut xm) = (x, x);
            xp[m] += h;
            xm[m] -= h;
            let (mut op, mut om) = ([0.0; NOUT], [0.0; NOUT]);
            f.eval(&xp, &mut op, None);
            f.eval(&xm, &mut om, None);
            for k in 0..NOUT {
                let fd = (op[k] - om[k]) / (2.0 * h);
                let exact = jac[k * NIN + m];
                let scale = fd.abs().max(exact.abs()).max(1e-6 * out[k].abs() / h);
                assert!(
                    (fd - exact).abs() <= 1e-4 * scale + 1e-9,
                    "elastic {elastic}, damping {damping}: ∂out{k}/∂in{m} = {exact}, \
                     central difference {fd}"
                );
            }
        }
    }
}

#[test]
fn hand_derived_kernel_equals_the_generic_one() {
    use crate::contact::creep_force::CreepLaw;
    let laws = [
        CreepLaw::KalkerLinear,
        CreepLaw::JohnsonVermeulen,
        CreepLaw::ShenHedrickElkins,
    ];
    // on the tread, on the flange root, one wheel nearly unloaded, fully saturated, one
    // wheel lifted (the kernel computes both wheels side by side: each takes its own
    // branches)
    let states: [(f64, f64, f64, f64); 5] = [
        (2.3e-3, 1e-5, 0.05, 1.0),
        (6.4e-3, -2e-5, -0.08, 1.0),
        (-4.1e-3, 3.5e-4, 0.02, 1.0),
        (1.2e-3, 5e-6, 0.6, 4.0),
        (1.5e-3, 4e-3, 0.03, 1.0),
    ];
    let mut checked = 0;
    for elastic in [false, true] {
        for law in laws {
            for creep_forces in [true, false] {
                for &(y, roll_offset, ydot, scale) in &states {
                    let mut f = kernel(elastic, 0.0);
                    f.mechanics = Arc::new(ContactMechanics::new(law, f.material));
                    f.creep_forces = creep_forces;
                    f.creep_scale = scale;
                    assert!(f.has_hand_derived());
                    let mut x = [0.0; NIN];
                    x[input::Y] = y;
                    x[input::YAW] = -2e-3;
                    x[input::Y_DOT] = ydot;
                    x[input::Z_DOT] = -0.01;
                    x[input::ROLL_DOT] = 0.03;
                    x[input::X_DOT] = 0.002;
                    x[input::PITCH_DOT] = 0.3;
                    x[input::YAW_DOT] = -0.02;
                    let mut o = [0.0; NOUT];
                    f.eval_generic(&x, &mut o, None);
                    x[input::ROLL] = o[output::ROLL_TABLE] + roll_offset;
                    if elastic {
                        x[input::Z] = o[output::Z_TABLE] - 1.1e-4;
                    } else {
                        x[input::LOAD] = 110e3;
                    }
                    let (mut og, mut jg) = ([0.0; NOUT], vec![0.0; NOUT * NIN]);
                    let (mut oh, mut jh) = ([0.0; NOUT], vec![0.0; NOUT * NIN]);
                    let mut ov = [0.0; NOUT];
                    f.eval_generic(&x, &mut og, Some(&mut jg));
                    if roll_offset > 1e-3 {
                        let loads = [0, 1].map(|i| og[wheel_output(i, "N")]);
                        assert!(
                            loads.iter().filter(|n| **n == 0.0).count() == 1,
                            "one wheel lifted: {loads:?}"
                        );
                    }
                    f.hand_derived::<true>(&x, &mut oh, &mut jh, Rows::ALL);
                    f.hand_derived::<false>(&x, &mut ov, &mut [], Rows::ALL);
                    // the rows asked for alone (the Corail's: lateral force, roll and
                    // yaw moments), the same; the others untouched
                    let mut jf = vec![f64::NAN; NOUT * NIN];
                    let mut asked = vec![false; NOUT];
                    for k in [1, 3, 5] {
                        asked[k] = true;
                    }
                    f.hand_derived::<true>(&x, &mut [0.0; NOUT], &mut jf, Rows::asked(&asked));
                    for (k, (a, b)) in jf.chunks(NIN).zip(jh.chunks(NIN)).enumerate() {
                        if asked[k] {
                            assert_eq!(a, b, "row {k}");
                        } else {
                            assert!(a.iter().all(|v| v.is_nan()), "row {k} untouched");
                        }
                    }
                    let case = format!(
                        "elastic {elastic}, {law:?}, creep {creep_forces}, y {y}, scale {scale}"
                    );
                    for k in 0..NOUT {
                        let name = f.output_name(k).unwrap();
                        let tol = 1e-12 * og[k].abs().max(1e-300);
                        assert!(
                            (oh[k] - og[k]).abs() <= tol,
                            "{case}: {name} {} vs {}",
                            oh[k],
                            og[k]
                        );
                        // the dual numbers round differently from f64 (a/b as a·(1/b))
                        assert!(
                            (ov[k] - oh[k]).abs() <= 1e-14 * oh[k].abs(),
                            "{case}: {name} without partials {} vs {}",
                            ov[k],
                            oh[k]
                        );
                        let row = &jg[k * NIN..(k + 1) * NIN];
                        // identically constant outputs (ΣN cos γ = Q) have partials
                        // of rounding size, from cancelling terms of the output's size
                        let scale = row.iter().fold(og[k].abs(), |m, v| m.max(v.abs()));
                        for m in 0..NIN {
                            let (a, b) = (jh[k * NIN + m], row[m]);
                            assert!(
                                (a - b).abs() <= 1e-9 * scale,
                                "{case}: ∂{name}/∂{} = {a}, generic {b}",
                                f.input_name(m).unwrap()
                            );
                        }
                    }
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 60);
}

#[test]
fn fast_cube_root_is_within_1e_14() {
    let mut u = 1e-300;
    while u < 1e300 {
        for f in [1.0, 1.37, 2.0, 3.1, 7.9] {
            let v = u * f;
            let (fast, exact) = (cbrt_fast(v), v.cbrt());
            assert!(
                (fast - exact).abs() <= 1e-14 * exact,
                "{v}: {fast} vs {exact}"
            );
        }
        u *= 10.0;
    }
    assert_eq!(cbrt_fast(0.0), 0.0);
    assert!(cbrt_fast(f64::NAN).is_nan());
}

#[test]
fn every_output_and_input_has_its_own_name() {
    let f = kernel(false, 0.0);
    let names: Vec<String> = (0..NOUT).map(|k| f.output_name(k).unwrap()).collect();
    let unique: std::collections::HashSet<&String> = names.iter().collect();
    assert_eq!(unique.len(), NOUT, "{names:?}");
    assert_eq!(names[wheel_output(1, "YQ")], "right.YQ");
    assert_eq!(names[output::HERTZ_CONSTANT + 1], "K_H.right");
    assert!(f.output_name(NOUT).is_none());
    assert_eq!(f.input_name(input::LOAD).as_deref(), Some("load"));
    assert!(f.input_name(NIN).is_none());
}

#[test]
fn quasi_static_loads_carry_the_load_to_the_solver_tolerance() {
    // from equal offsets to one wheel nearly unloaded: the common approach here is about
    // (Q/ΣcK)^{2/3} ≈ 85 µm, the offsets up to ±80 µm around it
    let f = QuasiStaticNormalFn;
    for k in 0..=40 {
        let spread = 2e-6 * f64::from(k);
        let x = [110e3, spread, -spread, 9e10, 8e10, 0.999, 0.998];
        let mut out = [0.0; 2];
        f.eval(&x, &mut out, None);
        let total = x[5] * out[0] + x[6] * out[1];
        assert!(
            (total - x[0]).abs() <= 2e-13 * x[0],
            "offsets ±{spread}: {total} for {}",
            x[0]
        );
    }
}
