//! Validation of the contact geometry and equivalent conicity against the literature, one test
//! per case: EN 15302 Annex E cases E1–E9 from their Δr tables, the full chain from the
//! Annex D reference profiles, and analytic cases. Each test prints its worst margin
//! (`cargo test -p engine --test contact_geometry -- --nocapture`); the figures are reported in
//! `validation/contact_geometry.md`.
//!
//! Reference data (with provenance files) under `validation/data/en15302/` and
//! `validation/data/profiles/`.

use std::path::{Path, PathBuf};

use engine::contact::conicity::{
    ConicityMethod, DeltaRConvention, DeltaRFunction, en15302_tolerance, equivalent_conicity,
};
use engine::contact::geometry::{ContactGeometry, ContactSetup, LEFT, RIGHT, RailPosition};
use engine::contact::profile::{RailProfile, WheelProfile};
use engine::contact::profile_io::{ProfileFormat, read_rail, read_wheel};
use engine::contact::table::{ContactTable, LateralGrid};
use engine::textdata::Table;

fn data(rel: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../validation/data/")).join(rel)
}

/// Reference rows of an Annex E case: (amplitude [m], tan γe, published lower, upper limit).
fn reference(case: u32) -> Vec<(f64, f64, f64, f64)> {
    let t = Table::read(&data(&format!("en15302/E{case}_reference_conicity.csv"))).unwrap();
    let a = t.column_named("amplitude_mm").unwrap();
    let v = t.column_named("tan_gamma_e").unwrap();
    let lo = t.column_named("tol_lower").unwrap();
    let hi = t.column_named("tol_upper").unwrap();
    (0..a.len())
        .map(|i| (a[i] * 1e-3, v[i], lo[i], hi[i]))
        .collect()
}

/// The outcome of comparing a conicity curve with an Annex E reference.
#[derive(Debug)]
struct CaseCheck {
    /// Amplitudes compared (those the Δr function covers).
    covered: usize,
    /// Smallest distance to the published limits (positive inside) and where.
    worst_margin: f64,
    worst_at: f64,
    /// Smallest margin against ±min(0.05, 0.5·tanγe) of the (rounded) reference value.
    worst_formula_margin: f64,
    /// Largest |ours − reference|.
    max_deviation: f64,
    failures: Vec<String>,
}

fn check_against_reference(case: u32, dr: &DeltaRFunction, label: &str) -> CaseCheck {
    let amax = dr.max_amplitude();
    let rows: Vec<_> = reference(case)
        .into_iter()
        .filter(|r| r.0 <= amax + 1e-9)
        .collect();
    let amps: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let ours = equivalent_conicity(dr, &amps, ConicityMethod::Harmonic).unwrap();
    let mut c = CaseCheck {
        covered: rows.len(),
        worst_margin: f64::INFINITY,
        worst_at: 0.0,
        worst_formula_margin: f64::INFINITY,
        max_deviation: 0.0,
        failures: Vec::new(),
    };
    for ((a, v, lo, hi), p) in rows.iter().zip(&ours) {
        let h = p.tan_gamma_e;
        let margin = (h - lo).min(hi - h);
        if margin < c.worst_margin {
            c.worst_margin = margin;
            c.worst_at = *a;
        }
        c.worst_formula_margin = c
            .worst_formula_margin
            .min(en15302_tolerance(*v) - (h - v).abs());
        c.max_deviation = c.max_deviation.max((h - v).abs());
        if margin < 0.0 {
            c.failures.push(format!(
                "{label} E{case} at {:.1} mm: tanγe = {h:.4}, limits [{lo:.3}, {hi:.3}]",
                a * 1e3
            ));
        }
    }
    println!(
        "{label} E{case}: {} amplitudes (1.0–{:.1} mm), worst margin {:.4} at {:.1} mm, worst margin to ±min(0.05, 0.5·tanγe) {:.4}, max |Δ| {:.4}",
        c.covered,
        amps.last().copied().unwrap_or(0.0) * 1e3,
        c.worst_margin,
        c.worst_at * 1e3,
        c.worst_formula_margin,
        c.max_deviation
    );
    c
}

fn annex_e_case(case: u32) {
    let dr = DeltaRFunction::read(
        &data(&format!("en15302/E{case}_delta_r.csv")),
        DeltaRConvention::En15302,
    )
    .unwrap();
    let c = check_against_reference(case, &dr, "Annex E Δr table");
    // the tables reach ±6.7–7.1 mm; with the offset of E5–E8 at least 1.0…5.0 mm are covered
    assert!(c.covered >= 41, "only {} amplitudes covered", c.covered);
    assert!(c.failures.is_empty(), "{:#?}", c.failures);
}

#[test]
fn en15302_annex_e_case_e1() {
    annex_e_case(1);
}
#[test]
fn en15302_annex_e_case_e2() {
    annex_e_case(2);
}
#[test]
fn en15302_annex_e_case_e3() {
    annex_e_case(3);
}
#[test]
fn en15302_annex_e_case_e4() {
    annex_e_case(4);
}
#[test]
fn en15302_annex_e_case_e5() {
    annex_e_case(5);
}
#[test]
fn en15302_annex_e_case_e6() {
    annex_e_case(6);
}
#[test]
fn en15302_annex_e_case_e7() {
    annex_e_case(7);
}
#[test]
fn en15302_annex_e_case_e8() {
    annex_e_case(8);
}
#[test]
fn en15302_annex_e_case_e9() {
    annex_e_case(9);
}

#[test]
fn en15302_annex_e_delta_r_sign_convention_is_converted_at_load() {
    // E5: wheel diameters right/left 920/918 mm, so r_right − r_left = +1 mm at y = 0. In the
    // engine convention Δr = r_left − r_right = −1 mm, and a wheelset moved toward the left rail
    // (engine y > 0) increases r_left, i.e. the EN table at y_EN < 0.
    let en = Table::read(&data("en15302/E5_delta_r.csv")).unwrap();
    let dr = DeltaRFunction::from_table(&en, DeltaRConvention::En15302).unwrap();
    assert!((dr.value(0.0) + 1.0e-3).abs() < 1e-12);
    let y_en = en.column_named("y_mm").unwrap();
    let d_en = en.column_named("delta_r_mm").unwrap();
    for (y, d) in y_en.iter().zip(&d_en) {
        assert!(
            (dr.value(-y * 1e-3) + d * 1e-3).abs() < 1e-12,
            "at y_EN = {y}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Annex D: the full chain from the reference profiles

/// EN 15302 Annex E combinations: (right wheel, left wheel, right and left diameter [mm]).
fn annex_e_combination(case: u32) -> (&'static str, &'static str, f64, f64) {
    match case {
        1 => ("A", "A", 920.0, 920.0),
        2 => ("B", "B", 920.0, 920.0),
        3 => ("H", "H", 920.0, 920.0),
        4 => ("I", "I", 920.0, 920.0),
        5 => ("A", "A", 920.0, 918.0),
        6 => ("B", "B", 920.0, 918.0),
        7 => ("H", "H", 920.0, 918.0),
        8 => ("I", "I", 920.0, 918.0),
        9 => ("A", "B", 920.0, 920.0),
        _ => unreachable!(),
    }
}

fn annex_d_setup(case: u32, roll: bool) -> ContactSetup {
    let (right, left, d_right, d_left) = annex_e_combination(case);
    let wheel = |w: &str| {
        read_wheel(
            &data(&format!("en15302/wheel_R-UIC519-{w}.dat")),
            ProfileFormat::YzUp,
        )
        .unwrap()
    };
    let rail = read_rail(&data("en15302/rail_S-UIC519-A.dat"), ProfileFormat::YzUp).unwrap();
    ContactSetup {
        wheels: [wheel(left), wheel(right)],
        radius: [0.5e-3 * d_left, 0.5e-3 * d_right],
        flange_back_spacing: 1.360,
        rails: [rail.clone(), rail],
        inclination: 0.0,
        // Annex D gives the rail already placed and inclined in the centred wheel's frame
        rail_position: RailPosition::WheelFrame,
        roll,
        yaw: 0.0,
        two_point_gap: engine::contact::geometry::DEFAULT_TWO_POINT_GAP,
        rail_fit: engine::contact::profile::FitOptions::rail(),
    }
}

fn annex_d_table(case: u32, roll: bool) -> ContactTable {
    let g = ContactGeometry::new(&annex_d_setup(case, roll)).unwrap();
    ContactTable::compute(&g, &LateralGrid::new(-0.0072, 0.0072, 1e-4).unwrap()).unwrap()
}

/// Our Δr beside the tabulated Annex E Δr (both in the engine convention), over the table's
/// range: (max |difference| on |y| ≤ 4 mm, max overall) [m].
fn delta_r_difference(case: u32, t: &ContactTable) -> (f64, f64) {
    let en = DeltaRFunction::read(
        &data(&format!("en15302/E{case}_delta_r.csv")),
        DeltaRConvention::En15302,
    )
    .unwrap();
    let ours = t.delta_r_function().unwrap();
    let (mut tread, mut all) = (0.0_f64, 0.0_f64);
    for &y in en.y() {
        let d = (ours.value(y) - en.value(y)).abs();
        all = all.max(d);
        if y.abs() <= 4e-3 + 1e-12 {
            tread = tread.max(d);
        }
    }
    (tread, all)
}

/// The Annex D chain for one case: our no-roll Δr beside the Annex E table, and the conicity
/// from our Δr against the Annex E limits at every covered amplitude except `known_outside`
/// [mm], which are reported (and must still be outside, so that the list stays true).
fn annex_d_chain(case: u32, known_outside: &[f64]) {
    let t = annex_d_table(case, false);
    let (tread, all) = delta_r_difference(case, &t);
    println!(
        "Annex D chain E{case} (no roll): max |Δr − Δr_EN| = {:.4} mm for |y| ≤ 4 mm, {:.4} mm overall",
        tread * 1e3,
        all * 1e3
    );
    let c = check_against_reference(
        case,
        &t.delta_r_function().unwrap(),
        "Annex D chain, no roll",
    );
    assert!(c.covered >= 41, "only {} amplitudes covered", c.covered);
    let amplitude_of = |f: &String| -> f64 {
        f.split(" at ")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let outside: Vec<f64> = c.failures.iter().map(amplitude_of).collect();
    for f in &c.failures {
        println!("  outside the limits: {f}");
    }
    let unexpected: Vec<&String> = c
        .failures
        .iter()
        .filter(|f| {
            !known_outside
                .iter()
                .any(|k| (k - amplitude_of(f)).abs() < 1e-9)
        })
        .collect();
    assert!(unexpected.is_empty(), "{unexpected:#?}");
    for k in known_outside {
        assert!(
            outside.iter().any(|a| (a - k).abs() < 1e-9),
            "E{case} now passes at {k} mm: update the known list and the validation report"
        );
    }
}

#[test]
fn en15302_annex_d_chain_e1() {
    annex_d_chain(1, &[]);
}
#[test]
fn en15302_annex_d_chain_e2() {
    annex_d_chain(2, &[]);
}
/// E3 (wheels H/H): our contact jump from tread to flange root lies at y = 2.49588 mm, 4.1 µm
/// before the grid node at 2.5 mm, where the Annex E Δr table has not jumped yet (0.125 mm;
/// ours 2.386 mm). With Δr linear between 0.1 mm samples the jump moves by a whole step and
/// the conicity at the amplitudes whose turning points reach the next steps (2.5–2.7 mm) rises
/// above the limits; likewise at 6.7 mm for the flange jump 1.0 µm before the 6.7 mm node. Both
/// are below what the Annex D data resolve (see
/// `en15302_annex_d_e3_jump_lies_within_the_data_resolution_of_the_grid_node`). Not tuned away:
/// see `validation/contact_geometry.md` §2.
const E3_KNOWN_OUTSIDE: &[f64] = &[2.5, 2.6, 2.7, 6.7];

#[test]
fn en15302_annex_d_chain_e3() {
    annex_d_chain(3, E3_KNOWN_OUTSIDE);
}
#[test]
fn en15302_annex_d_chain_e4() {
    annex_d_chain(4, &[]);
}
#[test]
fn en15302_annex_d_chain_e5() {
    annex_d_chain(5, &[]);
}
#[test]
fn en15302_annex_d_chain_e6() {
    annex_d_chain(6, &[]);
}
#[test]
fn en15302_annex_d_chain_e7() {
    annex_d_chain(7, &[]);
}
#[test]
fn en15302_annex_d_chain_e8() {
    annex_d_chain(8, &[]);
}
#[test]
fn en15302_annex_d_chain_e9() {
    annex_d_chain(9, &[]);
}

/// The chain with wheelset roll, for the report: conicity margins with roll included.
#[test]
#[ignore = "report figures: the Annex D chain with wheelset roll (run with --ignored --nocapture)"]
fn en15302_annex_d_chain_with_roll_report() {
    for case in 1..=9 {
        let t = annex_d_table(case, true);
        let (tread, all) = delta_r_difference(case, &t);
        println!(
            "Annex D chain E{case} (roll): max |Δr − Δr_EN| = {:.4} mm for |y| ≤ 4 mm, {:.4} mm overall",
            tread * 1e3,
            all * 1e3
        );
        let _ =
            check_against_reference(case, &t.delta_r_function().unwrap(), "Annex D chain, roll");
    }
}

// ---------------------------------------------------------------------------------------------
// Analytic cases

/// A pure cone of conicity λ on knife-edge rails: without roll Δr = 2λy exactly, so tan γe = λ
/// at every amplitude.
///
/// With roll the wheelset rotates about its centre, which moves the contact on both cones. The
/// knife edge is a crown of radius ρ: a cone line touches it exactly when the line moved by ρ
/// along its normal passes through the crown centre, i.e. a knife edge at the centre under a
/// cone of radius r0 + ρ√(1 + λ²). A cone point at axle coordinate a (side-local, a = d + s) lies
/// at H = ±y + a cos φ + b sin φ, Z = z + a sin φ − b cos φ with b = r0' − λ(a − d); both
/// wheels on their knife edges fix φ and z (solved below by bisection, independently of the
/// contact search), and Δr = −λ(a_L − a_R). To first order in y and φ,
/// tan γe = λ·k/(k(1 + λ²) − λ(r0' + λd)), k the knife-edge distance from the track centre:
/// coned wheels that roll have a higher effective conicity (derived here from the two contact
/// conditions).
#[test]
fn cone_on_knife_edge_rails() {
    let lambda = 0.05;
    let r0 = 0.46;
    let rho = 0.2e-3;
    let mut setup = ContactSetup::symmetric(
        WheelProfile::cone(lambda, -0.060, 0.060),
        RailProfile::knife_edge(rho),
        0.0,
        1.435,
        1.360,
        r0,
    );
    // the knife edge is a 0.2 mm crown: resample it finely
    setup.rail_fit.spacing = 2e-6;
    for roll in [false, true] {
        setup.roll = roll;
        let g = ContactGeometry::new(&setup).unwrap();
        let t = ContactTable::compute(&g, &LateralGrid::new(-0.008, 0.008, 2e-4).unwrap()).unwrap();
        let k = g.rails[LEFT].top[0];
        let zk = g.rails[LEFT].top[1] - rho;
        let d = g.taping_line[LEFT];
        let r0e = r0 + rho * (1.0 + lambda * lambda).sqrt();
        // axle coordinate of the contact on one side (side-local shift sh, roll ph) and the
        // centre height it implies
        let side = |sh: f64, ph: f64| {
            let (sn, c) = ph.sin_cos();
            let a = (k - sh - sn * (r0e + lambda * d)) / (c - lambda * sn);
            let z = zk + c * (r0e + lambda * d) - a * (sn + lambda * c);
            (a, z)
        };
        let exact = |y: f64| {
            if !roll {
                return 2.0 * lambda * y;
            }
            let f = |phi: f64| side(y, phi).1 - side(-y, -phi).1;
            let (mut lo, mut hi) = (-0.05, 0.05);
            for _ in 0..200 {
                let m = 0.5 * (lo + hi);
                if (f(m) > 0.0) == (f(hi) > 0.0) {
                    hi = m;
                } else {
                    lo = m;
                }
            }
            let phi = 0.5 * (lo + hi);
            -lambda * (side(y, phi).0 - side(-y, -phi).0)
        };
        let worst = (0..t.len())
            .map(|i| (t.delta_r[i] - exact(t.y[i])).abs())
            .fold(0.0, f64::max);
        let dr = t.delta_r_function().unwrap();
        let amps: Vec<f64> = (1..=35).map(|k| f64::from(k) * 2e-4).collect();
        let cone = equivalent_conicity(&dr, &amps, ConicityMethod::Harmonic).unwrap();
        let lam_eff = if roll {
            lambda * k / (k * (1.0 + lambda * lambda) - lambda * (r0e + lambda * d))
        } else {
            lambda
        };
        let dev = cone
            .iter()
            .map(|p| (p.tan_gamma_e - lam_eff).abs())
            .fold(0.0, f64::max);

        println!(
            "cone λ = {lambda} on knife edges, roll {roll}: max |Δr − exact| = {:.2e} mm, max |tanγe − {lam_eff:.5}| = {dev:.2e}",
            worst * 1e3
        );
        // the rigid search reproduces the closed form
        assert!(worst < 1e-10, "Δr off by {worst} m");
        // tan γe: exact without roll; with roll the first-order value, to the second-order
        // terms (relative (y/k)² ≈ 1e-4 at 7 mm)
        assert!(dev < if roll { 5e-6 } else { 1e-9 }, "{dev}");
        // the contact on the rail stays at the knife edge
        for w in [LEFT, RIGHT] {
            for v in &t.wheels[w].rail_v {
                assert!(v.abs() < 2.0 * rho * lambda + 1e-7, "rail contact at {v}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Table 2 of Touati et al. 2018

/// Touati, Lamdouar & Bouyahyaoui (2018), IJMET 9(7), Table 2: equivalent conicity of S1002 on
/// 54E1, rails 1:20, gauge 1435 mm (`docs/sources.md` \[Touati 2018\]; the value at 2.0 mm is
/// printed "0.009917 191" and read as 0.009917191). Amplitude [mm], tan γe.
const TOUATI2018_TABLE_2: [(f64, f64); 31] = [
    (0.2, 0.008735159),
    (0.4, 0.009319714),
    (0.6, 0.00942403),
    (0.8, 0.009459827),
    (1.0, 0.009479378),
    (1.2, 0.009495318),
    (1.4, 0.009511739),
    (1.6, 0.009530205),
    (1.8, 0.009681145),
    (2.0, 0.009917191),
    (2.2, 0.009999693),
    (2.4, 0.010051295),
    (2.6, 0.010090878),
    (2.8, 0.010126125),
    (3.0, 0.010160719),
    (3.2, 0.010196578),
    (3.4, 0.010295043),
    (3.6, 0.010448651),
    (3.8, 0.01053617),
    (4.0, 0.010610161),
    (4.2, 0.010678528),
    (4.4, 0.010744808),
    (4.6, 0.010810919),
    (4.8, 0.010979198),
    (5.0, 0.011095375),
    (5.2, 0.019561548),
    (5.4, 0.039177002),
    (5.6, 0.053426332),
    (5.8, 0.097229848),
    (6.0, 0.138239707),
    (6.2, 0.173454302),
];

fn our_conicity(roll: bool) -> Vec<f64> {
    let mut setup = ContactSetup::s1002_on_54e1_1in20();
    setup.roll = roll;
    let g = ContactGeometry::new(&setup).unwrap();
    let t = ContactTable::compute(&g, &LateralGrid::new(-0.015, 0.015, 1e-4).unwrap()).unwrap();
    let amps: Vec<f64> = TOUATI2018_TABLE_2.iter().map(|r| r.0 * 1e-3).collect();
    equivalent_conicity(
        &t.delta_r_function().unwrap(),
        &amps,
        ConicityMethod::Harmonic,
    )
    .unwrap()
    .iter()
    .map(|p| p.tan_gamma_e)
    .collect()
}

/// Our S1002/54E1 1:20 conicity beside Table 2 of Touati et al. 2018 (printed for the validation report).
/// Not a tuned match: the checks are the physics the table shows — tan γe ≈ 0.01 up to 5 mm
/// (the flat S1002 tread where the inclined 54E1 crown touches it) within 10 %, and the rise
/// past 0.1 by 6.2 mm once the flange root takes over.
#[test]
fn touati2018_table_2_s1002_on_54e1_1_in_20() {
    let no_roll = our_conicity(false);
    let roll = our_conicity(true);
    println!("ŷ [mm]  Touati et al. 2018 Table 2  ours (no roll)  diff  ours (roll)  diff");
    for (i, (a, s)) in TOUATI2018_TABLE_2.iter().enumerate() {
        println!(
            "{a:4.1}  {s:.6}  {:.6}  {:+.6}  {:.6}  {:+.6}",
            no_roll[i],
            no_roll[i] - s,
            roll[i],
            roll[i] - s
        );
    }
    for (i, (a, s)) in TOUATI2018_TABLE_2.iter().enumerate() {
        if (1.0..=5.0).contains(a) {
            assert!((no_roll[i] - s).abs() < 0.1 * s, "no roll at {a} mm");
            assert!((roll[i] - s).abs() < 0.1 * s, "roll at {a} mm");
        }
    }
    assert!(no_roll[30] > 0.1 && roll[30] > 0.1);
}

/// Our Δr (no roll) beside the Annex E Δr at whole millimetres, for the report.
#[test]
#[ignore = "report figures: Δr of the Annex D chain beside Annex E (run with --ignored --nocapture)"]
fn en15302_annex_d_delta_r_report() {
    for case in 1..=9 {
        let t = annex_d_table(case, false);
        let ours = t.delta_r_function().unwrap();
        let en = DeltaRFunction::read(
            &data(&format!("en15302/E{case}_delta_r.csv")),
            DeltaRConvention::En15302,
        )
        .unwrap();
        let row: Vec<String> = (-6..=6)
            .map(|k| {
                let y = f64::from(k) * 1e-3;
                format!("{:.3}/{:.3}", ours.value(y) * 1e3, en.value(y) * 1e3)
            })
            .collect();
        println!("E{case} Δr ours/EN at y = −6…6 mm: {}", row.join(" "));
    }
}

// ---------------------------------------------------------------------------------------------
// Annex D data: what the profile files hold, and how closely they fix the E3 contact jumps

/// The `y z` points [mm] of an Annex D file, in file order (increasing y).
fn annex_d_points(file: &str) -> Vec<[f64; 2]> {
    let text = std::fs::read_to_string(data(&format!("en15302/{file}"))).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1]]
        })
        .collect()
}

/// Value at `x` of the cubic through the four points nearest `x`.
fn local_cubic(p: &[[f64; 2]], x: f64) -> f64 {
    let i = p.partition_point(|q| q[0] < x).clamp(2, p.len() - 2);
    let idx = i - 2..i + 2;
    idx.clone()
        .map(|a| {
            let l: f64 = idx
                .clone()
                .filter(|&b| b != a)
                .map(|b| (x - p[b][0]) / (p[a][0] - p[b][0]))
                .product();
            l * p[a][1]
        })
        .sum()
}

/// Cubic spline through `(x, y)` with not-a-knot end conditions (the third derivative is
/// continuous at the second and the last-but-one knot).
struct NotAKnotSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl NotAKnotSpline {
    fn new(x: &[f64], y: &[f64]) -> Self {
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        // dense system for the second derivatives (n ≤ 136 here)
        let mut a = vec![vec![0.0; n + 1]; n];
        a[0][0] = h[1];
        a[0][1] = -(h[0] + h[1]);
        a[0][2] = h[0];
        a[n - 1][n - 3] = h[n - 2];
        a[n - 1][n - 2] = -(h[n - 3] + h[n - 2]);
        a[n - 1][n - 1] = h[n - 3];
        for i in 1..n - 1 {
            a[i][i - 1] = h[i - 1];
            a[i][i] = 2.0 * (h[i - 1] + h[i]);
            a[i][i + 1] = h[i];
            a[i][n] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
        }
        for c in 0..n {
            let p = (c..n)
                .max_by(|&r, &s| a[r][c].abs().total_cmp(&a[s][c].abs()))
                .unwrap();
            a.swap(c, p);
            for r in 0..n {
                if r != c && a[r][c] != 0.0 {
                    let f = a[r][c] / a[c][c];
                    for k in c..=n {
                        a[r][k] -= f * a[c][k];
                    }
                }
            }
        }
        let m = (0..n).map(|i| a[i][n] / a[i][i]).collect();
        Self {
            x: x.to_vec(),
            y: y.to_vec(),
            m,
        }
    }

    fn value(&self, t: f64) -> f64 {
        let i = (self.x.partition_point(|&k| k <= t).max(1) - 1).min(self.x.len() - 2);
        let h = self.x[i + 1] - self.x[i];
        let (a, b) = ((self.x[i + 1] - t) / h, (t - self.x[i]) / h);
        a * self.y[i]
            + b * self.y[i + 1]
            + ((a * a * a - a) * self.m[i] + (b * b * b - b) * self.m[i + 1]) * h * h / 6.0
    }
}

/// The five Annex D files (1001 points each, spacing 0.135 mm for the wheels, 0.0715 mm for
/// the rail) hold no more than a table at **1 mm** spacing with values to **0.001 mm**: the
/// not-a-knot cubic spline through the knots y = −70, −69, …, 65 mm (wheels) and y = −32.5,
/// −32, −31, …, 39 mm (rail), with the knot values rounded to 0.001 mm, reproduces every file
/// point to the file's own last digit. The knot values are read off the files by a local cubic
/// (they land within 0.15 µm of a multiple of 0.001 mm before rounding). So whatever the
/// profiles are between those knots is the transcriber's spline, not the standard's data.
#[test]
fn en15302_annex_d_profile_files_are_splines_through_a_1_mm_table() {
    let rail_knots: Vec<f64> = std::iter::once(-32.5)
        .chain((-32..=39).map(f64::from))
        .collect();
    let wheel_knots: Vec<f64> = (-70..=65).map(f64::from).collect();
    let files = [
        ("rail_S-UIC519-A.dat", &rail_knots),
        ("wheel_R-UIC519-A.dat", &wheel_knots),
        ("wheel_R-UIC519-B.dat", &wheel_knots),
        ("wheel_R-UIC519-H.dat", &wheel_knots),
        ("wheel_R-UIC519-I.dat", &wheel_knots),
    ];
    for (file, knots) in files {
        let p = annex_d_points(file);
        let raw: Vec<f64> = knots.iter().map(|&x| local_cubic(&p, x)).collect();
        let off_digit = raw
            .iter()
            .map(|z| (z * 1e3 - (z * 1e3).round()).abs() * 1e-3)
            .fold(0.0, f64::max);
        let z: Vec<f64> = raw.iter().map(|z| (z * 1e3).round() * 1e-3).collect();
        let s = NotAKnotSpline::new(knots, &z);
        let err = p
            .iter()
            .map(|q| (s.value(q[0]) - q[1]).abs())
            .fold(0.0, f64::max);
        println!(
            "{file}: {} knots at 1 mm, values {:.2} µm off 0.001 mm at most; the not-a-knot spline through them reproduces all {} points to {:.2e} mm",
            knots.len(),
            off_digit * 1e3,
            p.len(),
            err
        );
        assert!(
            off_digit < 0.2e-3,
            "{file}: knot value {off_digit} mm off the 0.001 mm digits"
        );
        // the wheel files carry 6 decimals, the rail file 5 (and A, I 5 in places)
        assert!(err < 6e-6, "{file}: spline differs by {err} mm");
    }
}

/// The E3 chain (wheels H/H, no roll) with variations of its input, for the jump analysis:
/// smoothing half-widths of wheel and rail [m], a lateral shift of both rails toward the field
/// side [m], and a lift of the wheel surface (a smaller radius) flange-ward of the kink of
/// wheel H between its 1:40 tread and its 1:5 flange-root cone [m].
fn e3_geometry(window: f64, rail_shift: f64, wheel_lift: f64) -> ContactGeometry {
    e3_geometry_from(
        &data("en15302/wheel_R-UIC519-H.dat"),
        &data("en15302/rail_S-UIC519-A.dat"),
        window,
        rail_shift,
        wheel_lift,
    )
}

fn e3_geometry_from(
    wheel_file: &Path,
    rail_file: &Path,
    window: f64,
    rail_shift: f64,
    wheel_lift: f64,
) -> ContactGeometry {
    use engine::contact::profile::{EN13715_FLANGE_BACK, FitOptions};
    use engine::contact::profile_io::{ProfileKind, ReadOptions, read_points};
    let wheel_fit = FitOptions {
        window,
        ..FitOptions::wheel()
    };
    let rail_fit = FitOptions {
        window,
        ..FitOptions::rail()
    };
    let mut wp = read_points(
        wheel_file,
        ProfileKind::Wheel,
        &ReadOptions::wheel(ProfileFormat::YzUp),
    )
    .unwrap();
    // wheel H (1 mm table): 1:40 cone z = 0.025·s, 1:5 cone z = 0.2·s + 1.79 mm; they meet at
    // s = −1.79/0.175 = −10.229 mm
    for q in &mut wp.points {
        if q[0] < -1.79e-3 / 0.175 {
            q[1] -= wheel_lift;
        }
    }
    let wheel =
        WheelProfile::from_points("R-UIC519-H", &wp, EN13715_FLANGE_BACK, &wheel_fit).unwrap();
    let mut rp = read_points(
        rail_file,
        ProfileKind::Rail,
        &ReadOptions::rail(ProfileFormat::YzUp),
    )
    .unwrap();
    for q in &mut rp.points {
        q[0] += rail_shift;
    }
    let rail = RailProfile::from_points("S-UIC519-A", rp, window);
    let mut setup = annex_d_setup(3, false);
    setup.wheels = [wheel.clone(), wheel];
    setup.rails = [rail.clone(), rail];
    setup.rail_fit = rail_fit;
    ContactGeometry::new(&setup).unwrap()
}

/// Displacement [m] (engine convention: toward the left rail) in [lo, hi] at which the left
/// wheel's contact crosses `s_split` on the wheel toward the flange, to 1e-12 m.
fn contact_jump(g: &ContactGeometry, lo: f64, hi: f64, s_split: f64) -> f64 {
    let beyond = |y: f64| g.solve(y).unwrap().wheels[LEFT].wheel_s < s_split;
    assert!(
        !beyond(lo) && beyond(hi),
        "no jump across {s_split} m in [{lo}, {hi}] m"
    );
    let (mut a, mut b) = (lo, hi);
    while b - a > 1e-12 {
        let m = 0.5 * (a + b);
        if beyond(m) {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

/// The two contact jumps of E3: tread (s ≈ +8 mm) → flange root (s ≈ −19 mm), and flange root
/// → flange (s ≈ −36 mm) [m].
fn e3_jumps(g: &ContactGeometry) -> (f64, f64) {
    (
        contact_jump(g, 2.4e-3, 2.6e-3, -10e-3),
        contact_jump(g, 6.6e-3, 6.8e-3, -30e-3),
    )
}

/// How closely the Annex D data fix the E3 jumps, against the 0.1 mm grid nodes 2.5 and 6.7 mm
/// where the Annex E Δr has not jumped yet.
///
/// No roll: each wheel is lowered onto its rail, so the jump is where the vertical gaps of two
/// zones become equal. For a cone of slope k the gap falls by k per unit of y, so the tread →
/// root jump moves by 1 µm per µm of lateral rail shift and by 1/(0.2 − 0.025) = 5.7 µm per µm
/// of height between the two cones. The files hold values to 0.001 mm (see
/// `en15302_annex_d_profile_files_are_splines_through_a_1_mm_table`): each of the four heights
/// that fix the jump (the two cones' intercepts and the rail's support heights at slopes 0.025
/// and 0.2) is known to ±0.5 µm, so the jump to ±4 × 0.5 µm / 0.175 = ±11.4 µm.
#[test]
fn en15302_annex_d_e3_jump_lies_within_the_data_resolution_of_the_grid_node() {
    let g = e3_geometry(1e-3, 0.0, 0.0);
    let (y1, y2) = e3_jumps(&g);
    let gap = |y: f64| {
        g.solve(y).unwrap().wheels[LEFT]
            .secondary
            .map_or(f64::NAN, |s| s.gap)
    };
    println!(
        "E3 jumps (1 mm smoothing): tread → root at {:.5} mm ({:.2} µm before 2.5 mm; gap of the tread there {:.3} µm), root → flange at {:.5} mm ({:.2} µm before 6.7 mm; gap of the root there {:.3} µm)",
        y1 * 1e3,
        (2.5e-3 - y1) * 1e6,
        gap(2.5e-3) * 1e6,
        y2 * 1e3,
        (6.7e-3 - y2) * 1e6,
        gap(6.7e-3) * 1e6
    );
    let resolution = 4.0 * 0.5e-6 / 0.175;
    assert!(
        y1 < 2.5e-3 && 2.5e-3 - y1 < resolution,
        "the tread jump at {y1} m is no longer within the data resolution before 2.5 mm: update the E3 note"
    );
    assert!(y2 < 6.7e-3 && 6.7e-3 - y2 < 5e-6, "flange jump at {y2} m");

    // sensitivities, measured through the whole chain
    let (s1, s2) = e3_jumps(&e3_geometry(1e-3, 1e-6, 0.0));
    let (l1, _) = e3_jumps(&e3_geometry(1e-3, 0.0, 0.5e-6));
    println!(
        "  rails 1 µm further out (gauge +2 µm): jumps move by {:.3} / {:.3} µm; wheel H 0.5 µm higher flange-ward of its 1:40/1:5 kink: tread jump moves by {:.3} µm",
        (s1 - y1) * 1e6,
        (s2 - y2) * 1e6,
        (l1 - y1) * 1e6
    );
    assert!(((s1 - y1) - 1e-6).abs() < 0.05e-6 && ((s2 - y2) - 1e-6).abs() < 0.05e-6);
    assert!(((l1 - y1) - 0.5e-6 / 0.175).abs() < 0.1e-6);
}

/// The 1 mm knot table behind an Annex D file (see
/// `en15302_annex_d_profile_files_are_splines_through_a_1_mm_table`).
fn annex_d_knots(file: &str) -> (Vec<f64>, Vec<f64>) {
    let p = annex_d_points(file);
    let x: Vec<f64> = if file.starts_with("rail") {
        std::iter::once(-32.5)
            .chain((-32..=39).map(f64::from))
            .collect()
    } else {
        (-70..=65).map(f64::from).collect()
    };
    let z = x
        .iter()
        .map(|&k| (local_cubic(&p, k) * 1e3).round() * 1e-3)
        .collect();
    (x, z)
}

/// Shape-preserving piecewise cubic Hermite interpolation (Fritsch–Carlson slopes, weighted
/// harmonic mean; Fritsch & Butland 1984) of `(x, y)` at `t`.
fn pchip(x: &[f64], y: &[f64], t: f64) -> f64 {
    let n = x.len();
    let h = |i: usize| x[i + 1] - x[i];
    let d = |i: usize| (y[i + 1] - y[i]) / h(i);
    let slope = |i: usize| -> f64 {
        if i == 0 {
            return d(0);
        }
        if i == n - 1 {
            return d(n - 2);
        }
        let (d0, d1) = (d(i - 1), d(i));
        if d0 * d1 <= 0.0 {
            return 0.0;
        }
        let (w1, w2) = (2.0 * h(i) + h(i - 1), h(i) + 2.0 * h(i - 1));
        (w1 + w2) / (w1 / d0 + w2 / d1)
    };
    let i = (x.partition_point(|&k| k <= t).max(1) - 1).min(n - 2);
    let s = (t - x[i]) / h(i);
    let (h00, h10) = (
        2.0 * s.powi(3) - 3.0 * s * s + 1.0,
        s.powi(3) - 2.0 * s * s + s,
    );
    let (h01, h11) = (-2.0 * s.powi(3) + 3.0 * s * s, s.powi(3) - s * s);
    h00 * y[i] + h10 * h(i) * slope(i) + h01 * y[i + 1] + h11 * h(i) * slope(i + 1)
}

/// An interpolant of a knot table: `(x, y, t)` → value at t.
type Interpolant<'a> = &'a dyn Fn(&[f64], &[f64], f64) -> f64;

/// The knot table of an Annex D file resampled every `step` mm by `f`, written to a
/// temporary `y z` file.
fn resampled_annex_d(file: &str, step: f64, f: Interpolant) -> PathBuf {
    let (x, z) = annex_d_knots(file);
    let (lo, hi) = (x[0], x[x.len() - 1]);
    let n = ((hi - lo) / step).round() as usize;
    use std::fmt::Write;
    let mut text = String::new();
    for i in 0..=n {
        let t = lo + (hi - lo) * i as f64 / n as f64;
        writeln!(text, "{t:.6} {:.7}", f(&x, &z, t)).unwrap();
    }
    let path = std::env::temp_dir().join(format!(
        "annex_d_{}_{}_{file}",
        std::process::id(),
        step.to_bits()
    ));
    std::fs::write(&path, text).unwrap();
    path
}

/// Report: the E3 jumps under the smoothing half-widths of the profile fit, and the conicity of
/// E3 with the rails 5 µm further out (a gauge 0.01 mm wider), which puts the tread jump after
/// the 2.5 mm node. A sensitivity probe only: no validation uses a shifted rail.
#[test]
#[ignore = "report figures: E3 jump sensitivity (run with --ignored --nocapture)"]
fn en15302_annex_d_e3_jump_sensitivity_report() {
    let ours = annex_d_table(3, false).delta_r_function().unwrap();
    let en =
        DeltaRFunction::read(&data("en15302/E3_delta_r.csv"), DeltaRConvention::En15302).unwrap();
    let row: Vec<String> = (23..=28)
        .chain(65..=68)
        .map(|k| {
            let y = f64::from(k) * 1e-4;
            format!(
                "{:.1}: {:.4}/{:.4}",
                y * 1e3,
                ours.value(y) * 1e3,
                en.value(y) * 1e3
            )
        })
        .collect();
    println!("E3 Δr ours/EN [mm] near the jumps: {}", row.join("; "));
    for w in [0.3e-3, 0.5e-3, 1e-3, 2e-3] {
        let (y1, y2) = e3_jumps(&e3_geometry(w, 0.0, 0.0));
        println!(
            "E3 smoothing half-width {:.1} mm: tread → root jump at {:.5} mm, root → flange at {:.5} mm",
            w * 1e3,
            y1 * 1e3,
            y2 * 1e3
        );
    }
    // the same 1 mm tables, interpolated by a not-a-knot spline (as the files) and by PCHIP
    let spline = |x: &[f64], z: &[f64], t: f64| NotAKnotSpline::new(x, z).value(t);
    let interpolants: [(&str, Interpolant); 2] =
        [("not-a-knot spline", &spline), ("PCHIP", &pchip)];
    for (name, f) in interpolants {
        let w = resampled_annex_d("wheel_R-UIC519-H.dat", 0.05, f);
        let r = resampled_annex_d("rail_S-UIC519-A.dat", 0.025, f);
        let g = e3_geometry_from(&w, &r, 0.3e-3, 0.0, 0.0);
        let (y1, y2) = e3_jumps(&g);
        println!(
            "E3 from the 1 mm tables by {name} (0.3 mm smoothing): tread → root jump at {:.5} mm, root → flange at {:.5} mm",
            y1 * 1e3,
            y2 * 1e3
        );
        let t =
            ContactTable::compute(&g, &LateralGrid::new(-0.0072, 0.0072, 1e-4).unwrap()).unwrap();
        let c = check_against_reference(
            3,
            &t.delta_r_function().unwrap(),
            &format!("E3 from the 1 mm tables by {name}"),
        );
        for f in &c.failures {
            println!("  outside the limits: {f}");
        }
        let _ = std::fs::remove_file(w);
        let _ = std::fs::remove_file(r);
    }
    for shift in [5e-6, -5e-6] {
        let g = e3_geometry(1e-3, shift, 0.0);
        let (y1, y2) = e3_jumps(&g);
        println!(
            "E3 rails shifted {:+.0} µm (gauge {:+.3} mm): jumps at {:.5} / {:.5} mm",
            shift * 1e6,
            2.0 * shift * 1e3,
            y1 * 1e3,
            y2 * 1e3
        );
        let t =
            ContactTable::compute(&g, &LateralGrid::new(-0.0072, 0.0072, 1e-4).unwrap()).unwrap();
        let c = check_against_reference(
            3,
            &t.delta_r_function().unwrap(),
            &format!("E3 probe, rails {:+.0} µm", shift * 1e6),
        );
        for f in &c.failures {
            println!("  outside the limits: {f}");
        }
    }
}
