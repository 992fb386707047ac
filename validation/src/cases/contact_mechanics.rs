//! Contact mechanics: Hertz's ellipse, Kalker's linear coefficients, FASTSIM and the
//! saturation of the creep-force laws.
//!
//! - `contact.hertz.m_n_table`: the Hertz coefficients k = b/a, m, n, r_δ against θ, from
//!   `validation/data/kalker/hertz_m_n_vs_theta_computed.csv` (computed independently with
//!   scipy's elliptic integrals from Johnson 1985 ch. 4), within the file's 6-digit rounding.
//! - `contact.hertz.textbook_m_n`: the widely quoted table values m, n at θ = 30°, 60°, 90°.
//! - `contact.hertz.sphere_on_plane`: equal curvatures, a = (3NR/(4E*))^(1/3), δ = a²/R
//!   (Johnson 1985, eqs. 4.22–4.23).
//! - `contact.kalker.table_e3`: the engine's Kalker table reproduces Kalker (1990) Table E.3
//!   (C11, C22, C23 at ν = 0, 0.25, 0.5) at its nodes.
//! - `contact.fastsim.kalker1982`: the normalised FASTSIM test cases of Kalker (1982) with the
//!   paper's strip layout and 5 × 5 discretisation.
//! - `contact.creep.small_creepage`: every saturated law (Johnson–Vermeulen, Shen–Hedrick–
//!   Elkins, FASTSIM 20 × 20, Polach) tends to Kalker's linear theory at small creepage.
//! - `contact.creep.saturation`: at large creepage the resultant tends to μN (Polach's method
//!   to μN·s/s_C with spin, by its construction).

use std::f64::consts::PI;

use engine::contact::creep_force::{ContactMechanics, CreepInput, CreepLaw, PolachParams};
use engine::contact::fastsim::{FastsimGrid, NormalisedCreep, StripLayout, fastsim_normalised};
use engine::contact::hertz::{Material, hertz_ellipse, hertz_shape};
use engine::contact::kalker::KalkerTable;
use engine::diag::Error;

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::{TextTable, numeric_table};

/// (A, B) with A ≤ B and A + B = 1 for the angle θ: cos θ = (B − A)/(A + B).
fn curvatures(theta_deg: f64) -> (f64, f64) {
    let c = theta_deg.to_radians().cos();
    ((1.0 - c) / 2.0, f64::midpoint(1.0, c))
}

fn hertz_table() -> Result<Outcome, Error> {
    let t = numeric_table("kalker/hertz_m_n_vs_theta_computed.csv")?;
    let theta = t.column_named("theta_deg")?;
    let names = ["k_b_over_a", "m", "n", "r_delta"];
    let cols = names
        .iter()
        .map(|c| t.column_named(c))
        .collect::<Result<Vec<_>, _>>()?;
    let mut checks = Vec::new();
    for (i, &th) in theta.iter().enumerate() {
        let (a, b) = curvatures(th);
        let s = hertz_shape::<f64>(a, b)?;
        for (j, got) in [s.ratio, s.m, s.n, s.r_delta].into_iter().enumerate() {
            checks.push(Check::new(
                format!("{} at θ = {th}°", names[j]),
                got,
                cols[j][i],
                // printed with 6 significant digits: half a unit of the 6th digit
                Tolerance::Relative(5e-6),
                "-",
            ));
        }
    }
    Ok(Outcome::from(checks).with_note(
        "cos θ = (B − A)/(A + B); the engine solves Hertz's eccentricity relation directly",
    ))
}

fn hertz_textbook() -> Result<Outcome, Error> {
    // Widely quoted table values (hertz_m_n_vs_theta_computed.csv.source.txt), 3 decimals.
    let mut checks = Vec::new();
    for (theta, m, n) in [(30.0, 2.731, 0.493), (60.0, 1.486, 0.717), (90.0, 1.0, 1.0)] {
        let (a, b) = curvatures(theta);
        let s = hertz_shape::<f64>(a, b)?;
        checks.push(Check::new(
            format!("m at θ = {theta}°"),
            s.m,
            m,
            Tolerance::Absolute(5e-4),
            "-",
        ));
        checks.push(Check::new(
            format!("n at θ = {theta}°"),
            s.n,
            n,
            Tolerance::Absolute(5e-4),
            "-",
        ));
    }
    Ok(checks.into())
}

fn sphere_on_plane() -> Result<Outcome, Error> {
    // A 0.3 m sphere on a plane under 10 kN, steel (E = 210 GPa, ν = 0.3).
    let mat = Material::steel();
    let (r, n) = (0.3, 10e3);
    let c = hertz_ellipse::<f64>(n, 0.5 / r, 0.5 / r, &mat)?;
    let a = (3.0 * n * r / (4.0 * mat.contact_modulus())).cbrt();
    Ok(vec![
        Check::new(
            "semi-axis a",
            c.a * 1e3,
            a * 1e3,
            Tolerance::Relative(1e-12),
            "mm",
        ),
        Check::new(
            "semi-axis b",
            c.b * 1e3,
            a * 1e3,
            Tolerance::Relative(1e-12),
            "mm",
        ),
        Check::new(
            "approach δ",
            c.approach * 1e6,
            a * a / r * 1e6,
            Tolerance::Relative(1e-12),
            "µm",
        ),
    ]
    .into())
}

fn kalker_table() -> Result<Outcome, Error> {
    let t = TextTable::read("kalker/kalker_C11_C22_C23_table.csv")?;
    let side = t.column("ratio_type")?;
    let g = t.column("g")?;
    let mut checks = Vec::new();
    for (nu, suffix) in [(0.0, "nu0"), (0.25, "nu025"), (0.5, "nu05")] {
        let table = KalkerTable::new(nu);
        let cols = [
            t.column(&format!("C11_{suffix}"))?,
            t.column(&format!("C22_{suffix}"))?,
            t.column(&format!("C23_{suffix}"))?,
        ];
        for row in 0..t.rows.len() {
            let gv = t.number(row, g)?;
            let s = t.text(row, side);
            let (a, b) = if s == "a/b" { (gv, 1.0) } else { (1.0, gv) };
            let c = table.coefficients::<f64>(a, b);
            for (name, got, col) in [
                ("C11", c.c11, cols[0]),
                ("C22", c.c22, cols[1]),
                ("C23", c.c23, cols[2]),
            ] {
                checks.push(Check::new(
                    format!("{name} at {s} = {gv}, ν = {nu}"),
                    got,
                    t.number(row, col)?,
                    // at the table's nodes the interpolation returns the node
                    Tolerance::Relative(1e-12),
                    "-",
                ));
            }
        }
    }
    Ok(Outcome::from(checks).with_note(
        "between nodes: linear in min(a/b, b/a), parabolic in ν on 1/C (CONTACT's rule)",
    ))
}

fn fastsim_kalker1982() -> Result<Outcome, Error> {
    let t = numeric_table("kalker/fastsim_kalker1982_reference_cases.csv")?;
    let col = |n: &str| t.column_named(n);
    let (case, ux, uy, fx, fy) = (col("case")?, col("ux")?, col("uy")?, col("fx")?, col("fy")?);
    let (mx, my, tol, tx, ty) = (col("mx")?, col("my")?, col("tol")?, col("Tx")?, col("Ty")?);
    let mut checks = Vec::new();
    for i in 0..ux.len() {
        let grid = FastsimGrid {
            nx: mx[i] as usize,
            ny: my[i] as usize,
            layout: StripLayout::Kalker1982 { tol: tol[i] },
        };
        let r = fastsim_normalised(
            &NormalisedCreep {
                ux: ux[i],
                uy: uy[i],
                fx: fx[i],
                fy: fy[i],
            },
            &grid,
        );
        let label = format!(
            "case {} (ux {}, uy {}, fx {}, fy {}, TOL {})",
            case[i], ux[i], uy[i], fx[i], fy[i], tol[i]
        );
        // The reference's Tx has the opposite sign: in the engine the force opposes ux > 0.
        checks.push(
            Check::new(
                format!("Tx = Fx/(μN), {label}"),
                -r.tx,
                tx[i],
                // printed with 4 decimals
                Tolerance::Absolute(5e-5),
                "-",
            )
            .with_note("sign flipped to the reference's convention"),
        );
        checks.push(Check::new(
            format!("Ty = Fy/(μN), {label}"),
            r.ty,
            ty[i],
            Tolerance::Absolute(5e-5),
            "-",
        ));
    }
    Ok(Outcome::from(checks).with_note(
        "reference values quoted by criogenox/C_Normal_Tangential_Railway_Contact and attributed \
         to Kalker (1982); not verified against the paper itself",
    ))
}

/// A tread contact like the Corail wheel of the worked Hertz example in docs/sources.md
/// \[Johnson 1985\] (N = 51.5 kN, r0 = 0.445 m, cone on a R300 crown).
fn tread(xi_x: f64, xi_y: f64, phi: f64) -> CreepInput<f64> {
    CreepInput {
        normal_force: 51.5e3,
        a: 5.65e-3,
        b: 4.34e-3,
        xi_x,
        xi_y,
        phi,
        mu: 0.4,
    }
}

fn saturated_laws() -> [(CreepLaw, &'static str); 4] {
    [
        (CreepLaw::JohnsonVermeulen, "Johnson–Vermeulen"),
        (CreepLaw::ShenHedrickElkins, "Shen–Hedrick–Elkins"),
        (CreepLaw::Fastsim(FastsimGrid::default()), "FASTSIM 20×20"),
        (CreepLaw::Polach(PolachParams::default()), "Polach"),
    ]
}

fn small_creepage() -> Outcome {
    let mat = Material::steel();
    let lin = ContactMechanics::new(CreepLaw::KalkerLinear, mat);
    let mut checks = Vec::new();
    for (law, name) in saturated_laws() {
        let m = ContactMechanics::new(law, mat);
        for (xx, xy, phi, what) in [
            (1e-6, 0.0, 0.0, "Fx at ξx = 1e-6"),
            (0.0, 1e-6, 0.0, "Fy at ξy = 1e-6"),
            (0.0, 0.0, 1e-4, "Fy at φ = 1e-4 1/m"),
        ] {
            // Johnson–Vermeulen's theory has no spin
            if matches!(law, CreepLaw::JohnsonVermeulen) && phi != 0.0 {
                continue;
            }
            let r = lin.creep_forces(&tread(xx, xy, phi));
            let f = m.creep_forces(&tread(xx, xy, phi));
            let (got, want) = if xx == 0.0 {
                (f.fy, r.fy)
            } else {
                (f.fx, r.fx)
            };
            let (tol, note) = if matches!(law, CreepLaw::Fastsim(_)) {
                (0.01, "20 × 20 grid: about 1 % discretisation error")
            } else {
                // the saturation cubic's first correction, u/3 with u = F/(μN) ≈ 1e-4
                (1e-3, "")
            };
            checks.push(
                Check::new(
                    format!("{name}: {what}"),
                    got,
                    want,
                    Tolerance::Relative(tol),
                    "N",
                )
                .with_note(note),
            );
        }
    }
    Outcome::from(checks).with_note(
        "reference: Kalker's linear theory at the same contact (N = 51.5 kN, a = 5.65 mm, \
         b = 4.34 mm, μ = 0.4, steel)",
    )
}

fn saturation() -> Outcome {
    let mat = Material::steel();
    let mut checks = Vec::new();
    for (law, name) in saturated_laws() {
        let m = ContactMechanics::new(law, mat);
        for (xx, xy, phi) in [
            (0.5, 0.0, 0.0),
            (0.0, -0.5, 0.0),
            (0.3, 0.4, 0.0),
            (0.2, 0.2, 2.0),
        ] {
            let inp = tread(xx, xy, phi);
            let f = m.creep_forces(&inp);
            let ratio = f.fx.hypot(f.fy) / (inp.mu * inp.normal_force);
            let (want, tol, note) = match law {
                // the grid's quadrature of the traction bound
                CreepLaw::Fastsim(_) => (1.0, 0.01, String::new()),
                // Polach (1999) splits μN along (ξx, ξy)/s_C with s_C including the spin's
                // ξy + φa: with spin the resultant tends to μN·s/s_C.
                CreepLaw::Polach(_) => {
                    let syc = if (xy + phi * inp.a).abs() > xy.abs() {
                        xy + phi * inp.a
                    } else {
                        xy
                    };
                    let want = xx.hypot(xy) / xx.hypot(syc);
                    let note = if want < 1.0 {
                        "Polach with spin: s/s_C".to_string()
                    } else {
                        String::new()
                    };
                    (want, 1e-3, note)
                }
                // the cubic saturates exactly at u = 3
                _ => (1.0, 1e-12, String::new()),
            };
            checks.push(
                Check::new(
                    format!("{name}: |F|/(μN) at ξx {xx}, ξy {xy}, φ {phi} 1/m"),
                    ratio,
                    want,
                    Tolerance::Absolute(tol),
                    "-",
                )
                .with_note(note),
            );
        }
    }
    Outcome::from(checks).with_note(format!(
        "N = 51.5 kN, μ = 0.4, ellipse 5.65 × 4.34 mm; FASTSIM's bound integrates to 1 within \
         its grid (Kalker's 2/π = {:.4} normalisation)",
        2.0 / PI
    ))
}

pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "contact.hertz.m_n_table",
            "Hertz coefficients k, m, n, r_δ against θ",
            "Johnson (1985) Contact Mechanics ch. 4, computed table \
             (validation/data/kalker/hertz_m_n_vs_theta_computed.csv)",
            hertz_table,
        ),
        Case::new(
            "contact.hertz.textbook_m_n",
            "Hertz m, n: textbook table values",
            "Hertz coefficient table as widely quoted (e.g. Johnson 1985 ch. 4), 3 decimals",
            hertz_textbook,
        ),
        Case::new(
            "contact.hertz.sphere_on_plane",
            "Hertz: sphere on a plane, closed form",
            "Johnson (1985) eqs. 4.22–4.23",
            sphere_on_plane,
        ),
        Case::new(
            "contact.kalker.table_e3",
            "Kalker's C11, C22, C23 at the nodes of Table E.3",
            "Kalker (1990) Three-Dimensional Elastic Bodies in Rolling Contact, Table E.3, via \
             CONTACT m_hertz.f90 (validation/data/kalker/kalker_C11_C22_C23_table.csv)",
            kalker_table,
        ),
        Case::new(
            "contact.fastsim.kalker1982",
            "FASTSIM: Kalker's 1982 test cases (normalised forces)",
            "Kalker (1982) Vehicle System Dynamics 11(1):1–13, cases as quoted in \
             validation/data/kalker/fastsim_kalker1982_reference_cases.csv",
            fastsim_kalker1982,
        ),
        Case::new(
            "contact.creep.small_creepage",
            "Saturated creep laws tend to Kalker's linear theory at small creepage",
            "Kalker (1967) linear theory; Johnson & Vermeulen (1964); Shen, Hedrick & Elkins \
             (1983); Kalker (1982); Polach (1999)",
            || Ok(small_creepage()),
        ),
        Case::new(
            "contact.creep.saturation",
            "Saturated creep laws tend to the friction limit μN",
            "Coulomb limit of Johnson & Vermeulen (1964), Shen, Hedrick & Elkins (1983), \
             Kalker (1982), Polach (1999)",
            || Ok(saturation()),
        ),
    ]
}
