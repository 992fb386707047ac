//! EN 15302 (equivalent conicity, successor of UIC 519): the reference cases of Annex E.
//!
//! - `en15302.annex_e.E1` … `E9`: the equivalent conicity from each case's tabulated Δr
//!   (Annex E) by the engine's integration method, against the reference conicity within the
//!   Annex F limits, at every tabulated amplitude the Δr table covers.
//! - `en15302.annex_d.E1` … `E9`: the full chain — the Annex D reference profiles through the
//!   engine's rigid contact search to Δr, then to the conicity — against the same references.
//!   Wheelset roll is not included, because the Annex E Δr functions are no-roll functions
//!   (`validation/contact_geometry.md` §2).
//!
//! The limits are the published `tol_lower`/`tol_upper` columns, which equal
//! tan γe ± min(0.05, 0.5·tan γe) of the rounded reference except for E4's zero rows.
//! Data: `validation/data/en15302/` (transcriptions of the standard's tables, see the
//! `.source.txt` files).

use engine::contact::conicity::{
    ConicityMethod, DeltaRConvention, DeltaRFunction, equivalent_conicity,
};
use engine::contact::geometry::{
    ContactGeometry, ContactSetup, DEFAULT_TWO_POINT_GAP, RailPosition,
};
use engine::contact::profile::FitOptions;
use engine::contact::profile_io::{ProfileFormat, read_rail, read_wheel};
use engine::contact::table::{ContactTable, LateralGrid};
use engine::diag::Error;

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::{TextTable, data_path, numeric_table};

const SOURCE_E: &str = "EN 15302:2008+A1:2010 Annex E (Δr) and Annex F (limits), as transcribed \
     in criogenox/A_WRCC-Cpp-library data/dr_ce_E*_bench.dat (validation/data/en15302)";
const SOURCE_D: &str = "EN 15302:2008+A1:2010 Annex D profiles R-UIC519-A/B/H/I, S-UIC519-A; \
     Annex E/F references (validation/data/en15302)";

/// The Annex E combination of a case, from `E_cases_summary.csv`.
#[derive(Debug, Clone)]
struct Combination {
    right_wheel: String,
    left_wheel: String,
    rail: String,
    /// Wheel diameters [m].
    d_right: f64,
    d_left: f64,
}

fn combination(case: u32) -> Result<Combination, Error> {
    let t = TextTable::read("en15302/E_cases_summary.csv")?;
    let (c_case, c_rw, c_lw, c_rail, c_dr, c_dl) = (
        t.column("case")?,
        t.column("right_wheel")?,
        t.column("left_wheel")?,
        t.column("rail")?,
        t.column("D_right_mm")?,
        t.column("D_left_mm")?,
    );
    let name = format!("E{case}");
    let row = (0..t.rows.len())
        .find(|&r| t.text(r, c_case) == name)
        .ok_or_else(|| {
            Error::input(
                engine::diag::Location::file(&t.path),
                format!("no row for case {name}"),
            )
        })?;
    Ok(Combination {
        right_wheel: t.text(row, c_rw).to_string(),
        left_wheel: t.text(row, c_lw).to_string(),
        rail: t.text(row, c_rail).to_string(),
        // mm on file, m inside
        d_right: t.number(row, c_dr)? * 1e-3,
        d_left: t.number(row, c_dl)? * 1e-3,
    })
}

/// One reference row: amplitude [m], tan γe, published lower and upper limits.
struct ReferenceRow {
    amplitude: f64,
    tan_gamma_e: f64,
    lower: f64,
    upper: f64,
}

fn reference(case: u32) -> Result<Vec<ReferenceRow>, Error> {
    let t = numeric_table(&format!("en15302/E{case}_reference_conicity.csv"))?;
    let a = t.column_named("amplitude_mm")?;
    let v = t.column_named("tan_gamma_e")?;
    let lo = t.column_named("tol_lower")?;
    let hi = t.column_named("tol_upper")?;
    Ok((0..a.len())
        .map(|i| ReferenceRow {
            amplitude: a[i] * 1e-3,
            tan_gamma_e: v[i],
            lower: lo[i],
            upper: hi[i],
        })
        .collect())
}

/// The conicity of `dr` at every reference amplitude it covers, each a check against the
/// published limits; `note_for(amplitude [mm], check)` may explain a check.
fn conicity_checks(
    case: u32,
    dr: &DeltaRFunction,
    note_for: &dyn Fn(f64, &Check) -> Option<String>,
) -> Result<Outcome, Error> {
    let all = reference(case)?;
    let amax = dr.max_amplitude();
    let rows: Vec<&ReferenceRow> = all.iter().filter(|r| r.amplitude <= amax + 1e-9).collect();
    let amps: Vec<f64> = rows.iter().map(|r| r.amplitude).collect();
    let ours = equivalent_conicity(dr, &amps, ConicityMethod::Harmonic)?;
    let mut checks = Vec::with_capacity(rows.len());
    for (r, p) in rows.iter().zip(&ours) {
        let a_mm = r.amplitude * 1e3;
        let mut c = Check::new(
            format!("tan γe at ŷ = {a_mm:.1} mm"),
            p.tan_gamma_e,
            r.tan_gamma_e,
            Tolerance::Limits {
                lower: r.lower,
                upper: r.upper,
            },
            "-",
        );
        if let Some(n) = note_for(a_mm, &c) {
            c = c.with_note(n);
        }
        checks.push(c);
    }
    let (lo, hi) = dr.range();
    let mut out = Outcome::from(checks).with_note(format!(
        "Δr known on y = {:.1} … {:.1} mm: {} of the {} tabulated amplitudes are covered and checked",
        lo * 1e3,
        hi * 1e3,
        rows.len(),
        all.len()
    ));
    if all
        .iter()
        .any(|r| r.tan_gamma_e == 0.0 && r.lower == 0.0 && r.upper > 0.0)
    {
        out = out.with_note(
            "rows with tan γe = 0 carry the published band [0, upper], not ±min(0.05, 0.5·tan γe)",
        );
    }
    Ok(out)
}

fn annex_e(case: u32) -> Result<Outcome, Error> {
    let dr = DeltaRFunction::read(
        &data_path(&format!("en15302/E{case}_delta_r.csv")),
        DeltaRConvention::En15302,
    )?;
    conicity_checks(case, &dr, &|_, _| None)
}

/// The Annex D setup of a case, without roll (see the module header).
fn annex_d_setup(c: &Combination) -> Result<ContactSetup, Error> {
    let wheel = |name: &str| {
        read_wheel(
            &data_path(&format!("en15302/wheel_{name}.dat")),
            ProfileFormat::YzUp,
        )
    };
    let rail = read_rail(
        &data_path(&format!("en15302/rail_{}.dat", c.rail)),
        ProfileFormat::YzUp,
    )?;
    Ok(ContactSetup {
        wheels: [wheel(&c.left_wheel)?, wheel(&c.right_wheel)?],
        radius: [0.5 * c.d_left, 0.5 * c.d_right],
        // EN 15302 Annex E: flange-back spacing 1360 mm
        flange_back_spacing: 1.360,
        rails: [rail.clone(), rail],
        // Annex D gives the rail already inclined and placed in the centred wheel's frame
        inclination: 0.0,
        rail_position: RailPosition::WheelFrame,
        roll: false,
        yaw: 0.0,
        two_point_gap: DEFAULT_TWO_POINT_GAP,
        rail_fit: FitOptions::rail(),
    })
}

/// E3 (wheels H/H) leaves the limits at these amplitudes [mm] for a documented reason.
const E3_DOCUMENTED: [(f64, &str); 4] = [
    (2.5, E3_TREAD_JUMP),
    (2.6, E3_TREAD_JUMP),
    (2.7, E3_TREAD_JUMP),
    (6.7, E3_FLANGE_JUMP),
];
const E3_TREAD_JUMP: &str = "investigated, irreducible with the data: the contact jumps from \
     tread to flange root at y = 2.49588 mm, 4.1 µm before the 0.1 mm grid node where the Annex E \
     Δr has not jumped yet (a gap of 0.72 µm decides it); the Annex D files are splines through \
     a 1 mm table with values to 0.001 mm, which fixes this jump only to ±11.4 µm; with the rails \
     5 µm further out every amplitude passes (validation/contact_geometry.md §2). Not tuned away.";
const E3_FLANGE_JUMP: &str = "investigated, irreducible with the data: the flange-root → flange \
     jump at y = 6.69898 mm lies 1.0 µm before the 6.7 mm node (a gap of 1.05 µm); PCHIP \
     between the same 1 mm table points puts it at 6.7057 mm (validation/contact_geometry.md §2). \
     Not tuned away.";

fn annex_d(case: u32) -> Result<Outcome, Error> {
    let combination = combination(case)?;
    let g = ContactGeometry::new(&annex_d_setup(&combination)?)?;
    // Δr on the 0.1 mm grid of the Annex E tables, a little beyond their ±6.8 mm
    let t = ContactTable::compute(&g, &LateralGrid::new(-0.0072, 0.0072, 1e-4)?)?;
    let ours = t.delta_r_function()?;
    let note_for = |a_mm: f64, c: &Check| -> Option<String> {
        if case != 3 || c.pass {
            return None;
        }
        E3_DOCUMENTED
            .iter()
            .find(|(a, _)| (a - a_mm).abs() < 1e-6)
            .map(|(_, n)| (*n).to_string())
    };
    let out = conicity_checks(case, &ours, &note_for)?;

    // Our Δr beside the tabulated Δr, for the engineer (no tolerance is defined for it)
    let en = DeltaRFunction::read(
        &data_path(&format!("en15302/E{case}_delta_r.csv")),
        DeltaRConvention::En15302,
    )?;
    let (mut tread, mut all) = (0.0_f64, 0.0_f64);
    for &y in en.y() {
        let d = (ours.value(y) - en.value(y)).abs();
        all = all.max(d);
        if y.abs() <= 4e-3 + 1e-12 {
            tread = tread.max(d);
        }
    }
    Ok(out
        .with_note(format!(
            "wheels {} (left) / {} (right), {:.0}/{:.0} mm, rail {} placed as given in Annex D; \
             no wheelset roll (the Annex E Δr are no-roll functions)",
            combination.left_wheel,
            combination.right_wheel,
            combination.d_left * 1e3,
            combination.d_right * 1e3,
            combination.rail
        ))
        .with_note(format!(
            "our Δr vs Annex E Δr: max difference {:.3} mm for |y| ≤ 4 mm, {:.3} mm overall",
            tread * 1e3,
            all * 1e3
        )))
}

/// The 18 cases of this family.
pub fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    for case in 1..=9 {
        v.push(Case::new(
            format!("en15302.annex_e.E{case}"),
            format!("EN 15302 Annex E case E{case}: equivalent conicity from the tabulated Δr"),
            SOURCE_E,
            move || annex_e(case),
        ));
    }
    for case in 1..=9 {
        v.push(Case::new(
            format!("en15302.annex_d.E{case}"),
            format!(
                "EN 15302 Annex D chain E{case}: reference profiles → contact search → Δr → conicity"
            ),
            SOURCE_D,
            move || annex_d(case),
        ));
    }
    v
}
