//! Linear stability of coned wheelsets: kinematic wavelength and linear critical speed.
//!
//! - `stability.klingel.modes`: `models/examples/klingel_wheelset.yaml` (cones λ = 0.05 on
//!   54E1 1:20, creep coefficients ×1000, no suspension), linearised by `engine::stability`
//!   at 10 and 40 m/s, and the same wheelset with cones of λ = 0.01 and 0.005: the wavelength
//!   V/f of its kinematic mode against Klingel's L = 2π√(r0·b/λe) (Klingel 1883; Wickens 2003
//!   §2; docs/sources.md \[Klingel 1883\]), within 1 %, where that formula is a 1 %
//!   reference (its neglected roll-rate term √κ − 1 ≤ 0.5 %, i.e. the two low conicities);
//!   at every conicity against the same kinematics with the roll rate kept, 2π√(κ r0 b/λe);
//!   at 40 m/s on the same wheelset without the inertial load transfer Klingel's kinematics
//!   leave out (mass ÷10 with gravity ×10, spin inertia ÷10⁵; the full wheelset's growth of
//!   the wavelength with V² is reported beside it). b (half the contact-point distance), r0
//!   and the effective conicity λe = ½ dΔr/dy at y = 0 are read from the contact table of the
//!   same profiles (geometry validated by `conicity.*`); the note gives λe beside the
//!   nominal λ.
//! - `stability.klingel.run` (slow): the same wheelset released from 2 mm and integrated; the
//!   wavelength from the zero crossings of its lateral displacement.
//! - `stability.critical_speed.suspended_wheelset`: `models/examples/
//!   suspended_wheelset_conical.yaml`, the engine's linear critical speed and hunting
//!   frequency from `engine::stability::speed_scan` (eigenvalues of the symbolic Jacobian)
//!   against the Routh–Hurwitz stability boundary of the characteristic polynomial of the
//!   wheelset's lateral and yaw equations written out by hand below (Wickens 2003 ch. 4;
//!   Iwnicki 2006 ch. 8), solved for the speed by bisection — independent of the engine's
//!   assembly, Jacobian and eigen-solver. Tolerance 2 %. Inputs shared with the
//!   engine: the contact geometry at y = 0 (table) and Kalker's creep coefficients at the
//!   static load (`engine::contact`, validated by `contact.*`).

use std::f64::consts::PI;

use engine::analysis::modes::{ScanOptions, least_damped};
use engine::contact::command::{ProfileOptions, ProfileSource};
use engine::contact::geometry::{ContactGeometry, LEFT, RIGHT};
use engine::contact::hertz::{HertzTable, Material};
use engine::contact::kalker::KalkerTable;
use engine::contact::table::{ContactTable, LateralGrid};
use engine::diag::Error;
use engine::simulate::{sample, start_state};
use engine::spec::{ElementKindSpec, Spec};
use engine::stability::{linearise, modes_of, spec_at_speed, speed_scan};
use solvers::{Method, Settings};

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::repo_path;

const KLINGEL_MODEL: &str = "models/examples/klingel_wheelset.yaml";
const SUSPENDED_MODEL: &str = "models/examples/suspended_wheelset_conical.yaml";

/// The parameters of both shipped models (their files cite them): cone conicity, rolling
/// radius [m], wheelset mass [kg], spin and yaw inertia [kg m²], axlebox half-distance [m],
/// stiffness per axlebox longitudinal and lateral [N/m].
const LAMBDA: f64 = 0.05;
/// The kinematic wavelength within 1 %.
const KLINGEL_TOLERANCE: f64 = 0.01;
const R0: f64 = 0.445;
const M_W: f64 = 2000.0;
const I_WY: f64 = 84.0;
const I_WZ: f64 = 980.0;
const D_AB: f64 = 1.0;
const K_X: f64 = 5.0e5;
const K_Y: f64 = 2.5e5;
/// Standard gravity, the engine's default (CGPM 1901).
const G: f64 = 9.80665;

fn numerical(e: impl std::fmt::Display) -> Error {
    Error::Numerical(e.to_string())
}

fn load(rel: &str) -> Result<Spec, Error> {
    engine::load::load_model(&repo_path(rel))
}

/// Contact geometry of the centred coned wheelset at y = 0.
#[derive(Debug, Clone, Copy)]
struct Geometry {
    /// Effective conicity ½ dΔr/dy.
    lambda_e: f64,
    /// Half the distance between the contact points [m].
    b: f64,
    /// Rolling radius at y = 0 [m].
    r0: f64,
    /// Contact angle at y = 0 [rad].
    gamma0: f64,
    /// Roll of the wheelset per lateral displacement dφ/dy [rad/m].
    sigma: f64,
    /// ½ d(γ_L − γ_R)/dy [rad/m].
    kappa_gamma: f64,
    /// Relative curvatures A (rolling) and B (lateral) at the contact [1/m].
    a_curv: f64,
    b_curv: f64,
}

/// The contact table of cones `lambda` on 54E1 1:20 (as both models), with central differences
/// over ±0.5 mm.
fn geometry(lambda: f64) -> Result<Geometry, Error> {
    let cone = ProfileSource::parse(&format!("cone({lambda})"));
    let rail = ProfileSource::parse("54E1");
    let opts = ProfileOptions {
        wheel: [cone.clone(), cone],
        rail: [rail.clone(), rail],
        inclination: (1.0_f64 / 20.0).atan(),
        gauge: Some(1.435),
        flange_back: 1.360,
        radius: [R0; 2],
        roll: true,
        ..ProfileOptions::default()
    };
    let h = 5e-4;
    let geom = ContactGeometry::new(&opts.setup()?)?;
    let t = ContactTable::compute(&geom, &LateralGrid::new(-h, h, h)?)?;
    if t.len() != 3 || t.y[1].abs() > 1e-12 {
        return Err(numerical("unexpected contact-table grid"));
    }
    let d = |v: &[f64]| (v[2] - v[0]) / (2.0 * h);
    let (l, r) = (&t.wheels[LEFT], &t.wheels[RIGHT]);
    Ok(Geometry {
        lambda_e: 0.5 * d(&t.delta_r),
        b: 0.5 * (l.y_track[1] - r.y_track[1]),
        r0: 0.5 * (l.radius[1] + r.radius[1]),
        gamma0: 0.5 * (l.gamma[1] + r.gamma[1]),
        sigma: d(&t.roll),
        kappa_gamma: 0.5 * (d(&l.gamma) - d(&r.gamma)),
        a_curv: 0.5 * l.curvature_rolling[1],
        // the element's floor on B (engine::contact::element::B_MIN) is far below this
        b_curv: 0.5 * (l.curvature_wheel[1] + l.curvature_rail[1]),
    })
}

fn klingel_wavelength(g: &Geometry) -> f64 {
    2.0 * PI * (g.r0 * g.b / g.lambda_e).sqrt()
}

/// The factor on the lateral creepage's ẏ from the axle's roll, κ = cos γ0 (1 + σ r0) +
/// σ b sin γ0: the contact point of a wheelset rolling by φ = σ y moves sideways at r0 φ̇
/// (and the tilted contact plane adds b φ̇ sin γ0). Klingel's planar kinematics has κ = 1;
/// with κ the kinematic constraints ξy = 0, ξx = 0 give L = 2π√(κ r0 b/λe).
fn roll_rate_factor(g: &Geometry) -> f64 {
    g.gamma0.cos() * (1.0 + g.sigma * g.r0) + g.sigma * g.b * g.gamma0.sin()
}

/// The shipped Klingel model with its cones replaced by cones of conicity `lambda`.
fn klingel_spec(lambda: f64) -> Result<Spec, Error> {
    let mut spec = load(KLINGEL_MODEL)?;
    for e in &mut spec.elements {
        if let ElementKindSpec::WheelRail(w) = &mut e.kind {
            for p in w.wheel.iter_mut().flatten() {
                p.value = format!("cone({lambda})");
            }
        }
    }
    Ok(spec)
}

/// The same wheelset without the inertial load transfer Klingel's kinematics leave out: mass
/// ÷10 with gravity ×10 (the wheel loads, and with them the creep coefficients, unchanged) and
/// spin inertia ÷10⁵ (no gyroscopic roll moment).
fn inertia_free(spec: &Spec) -> Result<Spec, Error> {
    let mut s = spec.clone();
    s.set_parameter("m_w", &format!("{}", M_W / 10.0))?;
    s.set_parameter("Iwy", &format!("{}", I_WY * 1e-5))?;
    s.gravity = Some(engine::spec::ExprSrc {
        text: format!("{}", G * 10.0),
        loc: engine::diag::Location::None,
    });
    Ok(s)
}

/// The least-damped oscillatory mode's wavelength V/f [m] and damping ratio at `v`.
fn kinematic_wavelength(spec: &Spec, v: f64) -> Result<(f64, f64), Error> {
    let model = engine::compile::compile(&spec_at_speed(spec, v))?;
    let modes = modes_of(&linearise(&model)?)?;
    let m = least_damped(&modes, 0.01)
        .ok_or_else(|| numerical(format!("no oscillatory mode at {v} m/s")))?;
    Ok((v / m.damped_frequency_hz, m.damping_ratio))
}

fn klingel_modes() -> Result<Outcome, Error> {
    let mut checks = Vec::new();
    let mut notes = Vec::new();
    // The shipped model (λ = 0.05) and two low conicities. Klingel's planar kinematics leave
    // out the roll rate's share of the lateral creepage, which lengthens the wavelength by
    // √κ − 1 ≈ 0.3 λ: his formula is a 1 % reference only where that neglected term is at most
    // half the tolerance (λ ≲ 0.015 here); above, it is reported beside the engine, and the
    // check is against the same kinematics with the roll rate kept.
    for lambda in [LAMBDA, 0.01, 0.005] {
        let g = geometry(lambda)?;
        let spec = klingel_spec(lambda)?;
        let kappa = roll_rate_factor(&g);
        let (l10, z10) = kinematic_wavelength(&spec, 10.0)?;
        let klingel = klingel_wavelength(&g);
        let neglected = kappa.sqrt() - 1.0;
        if neglected <= 0.5 * KLINGEL_TOLERANCE {
            checks.push(Check::new(
                format!("λ = {lambda}: kinematic wavelength V/f at 10 m/s vs Klingel"),
                l10,
                klingel,
                Tolerance::Relative(KLINGEL_TOLERANCE),
                "m",
            ));
        } else {
            notes.push(format!(
                "λ = {lambda}: V/f at 10 m/s = {l10:.3} m against Klingel's planar {klingel:.3} m \
                 ({:+.2} %): not a check, because the roll-rate term Klingel neglects is \
                 √κ − 1 = {:.2} % here, more than half the 1 % tolerance; the checks below keep it",
                100.0 * (l10 / klingel - 1.0),
                100.0 * neglected
            ));
        }
        checks.push(
            Check::new(
                format!(
                    "λ = {lambda}: V/f at 10 m/s vs Klingel with the roll rate, 2π√(κ r0 b/λe)"
                ),
                l10,
                klingel * kappa.sqrt(),
                Tolerance::Relative(KLINGEL_TOLERANCE),
                "m",
            )
            .with_note(format!("ζ = {z10:.2e}")),
        );
        // At 40 m/s the full wheelset's wavelength is longer by an inertial effect Klingel's
        // kinematics leave out; the check is on the same wheelset without it (see the notes).
        let (l40, z40) = kinematic_wavelength(&spec, 40.0)?;
        let (f10, _) = kinematic_wavelength(&inertia_free(&spec)?, 10.0)?;
        let (f40, zf40) = kinematic_wavelength(&inertia_free(&spec)?, 40.0)?;
        checks.push(
            Check::new(
                format!(
                    "λ = {lambda}: V/f at 40 m/s, mass ÷10 at the same loads and spin inertia \
                     ÷10⁵, vs Klingel with the roll rate"
                ),
                f40,
                klingel * kappa.sqrt(),
                Tolerance::Relative(KLINGEL_TOLERANCE),
                "m",
            )
            .with_note(format!("ζ = {zf40:.2e}")),
        );
        notes.push(format!(
            "λ = {lambda}: the full wheelset's V/f grows from {l10:.3} m at 10 m/s to {l40:.3} m \
             at 40 m/s ({:+.2} %, ζ = {z40:.2e}); with mass ÷10 at the same loads and spin \
             inertia ÷10⁵ it stays at {f10:.3} m → {f40:.3} m ({:+.2} %)",
            100.0 * (l40 / l10 - 1.0),
            100.0 * (f40 / f10 - 1.0),
        ));
        notes.push(geometry_note(&g, lambda, kappa));
    }
    let mut out = Outcome::from(checks);
    out.notes = notes;
    Ok(out.with_note(
        "why the full wheelset's wavelength grows with speed (about as V²), measured: the growth \
         is the same with the creep coefficients ×10, ×100 or ×1000 and with Young's modulus \
         ÷100, it is absent with the roll held (and the table without roll), and it vanishes \
         (below 0.1 %) with the wheelset mass ÷10 and gravity ×10 (the same wheel loads, hence \
         the same creep coefficients) and the spin inertia ÷10⁵ (≈ 80 % of it goes with the \
         mass, 20 % with the spin inertia). So it comes from the lateral inertia force m ÿ, \
         carried by the creep forces at rail level r0 below the axle, and the gyroscopic \
         moment Iyy Ω ψ̇, both ∝ ω² ∝ V², which roll the wheelset against its contacts and \
         transfer load between the wheels. The route we infer (not separately measured): the \
         creep coefficients follow the loads and multiply creepages that are not zero at rest \
         (the spin of the coned treads, ±sin γ/r0), so the transfer changes creep forces in \
         proportion to the coefficients themselves and does not vanish as they grow. \
         Klingel's kinematics carry no loads; the 40 m/s checks are on the wheelset with the \
         effect removed, as above",
    ))
}

fn geometry_note(g: &Geometry, lambda: f64, kappa: f64) -> String {
    format!(
        "cone λ = {lambda} on 54E1 1:20, contact table at y = 0: b = {:.4} m, r0 = {:.4} m, \
         λe = {:.5} (the wheelset's roll raises it), σ = dφ/dy = {:.5} rad/m, κ = {kappa:.5}; \
         Klingel with λe: {:.3} m, with the nominal λ: {:.3} m",
        g.b,
        g.r0,
        g.lambda_e,
        g.sigma,
        klingel_wavelength(g),
        2.0 * PI * (g.r0 * g.b / lambda).sqrt()
    )
}

/// Times of upward zero crossings, linearly interpolated.
fn upward_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len())
        .filter(|&k| x[k - 1] < 0.0 && x[k] >= 0.0)
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * (-x[k - 1]) / (x[k] - x[k - 1]))
        .collect()
}

fn klingel_run() -> Result<Outcome, Error> {
    let g = geometry(LAMBDA)?;
    let kappa = roll_rate_factor(&g);
    let spec = load(KLINGEL_MODEL)?;
    let model = engine::compile::compile(&spec)?;
    let (y0, _) = start_state(&model)?;
    let iy = (0..model.ndof())
        .find(|&i| model.dofs[i].name == "ws.y")
        .ok_or_else(|| numerical("no ws.y"))?;
    let duration = 4.0;
    let times: Vec<f64> = (0..=4000)
        .map(|k| f64::from(k) * duration / 4000.0)
        .collect();
    let settings = Settings {
        rtol: 1e-8,
        atol: 1e-11,
        ..Settings::default()
    };
    let s = sample(&model, &y0, &times, Method::Bdf, &settings).map_err(numerical)?;
    let y: Vec<f64> = s.states.iter().map(|x| x[iy]).collect();
    let c = upward_crossings(&s.times, &y);
    if c.len() < 2 {
        return Err(numerical(format!("{} upward zero crossings", c.len())));
    }
    let period = (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64;
    Ok(Outcome::from(vec![
        Check::new(
            format!(
                "kinematic wavelength V·T from a {duration} s run vs Klingel with the roll rate"
            ),
            model.speed * period,
            klingel_wavelength(&g) * kappa.sqrt(),
            Tolerance::Relative(KLINGEL_TOLERANCE),
            "m",
        )
        .with_note(format!("{} upward zero crossings of ws.y", c.len())),
    ])
    .with_note(geometry_note(&g, LAMBDA, kappa)))
}

/// Polynomial in s with coefficients in increasing powers.
type Poly = Vec<f64>;

fn mul(p: &[f64], q: &[f64]) -> Poly {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}

fn sub(p: &[f64], q: &[f64]) -> Poly {
    (0..p.len().max(q.len()))
        .map(|i| p.get(i).copied().unwrap_or(0.0) - q.get(i).copied().unwrap_or(0.0))
        .collect()
}

/// Creep coefficients f11, f22 [N], f23 [N m], f33 [N m²] at the static load of one wheel.
fn creep_coefficients(g: &Geometry, normal_force: f64) -> Result<[f64; 4], Error> {
    let mat = Material::steel();
    let hz = HertzTable::global()
        .shape(g.a_curv, g.b_curv)
        .map_err(numerical)?
        .contact(normal_force, &mat);
    let c = KalkerTable::new(mat.poisson).creep_coefficients(hz.a, hz.b, mat.shear);
    Ok([c.f11, c.f22, c.f23, c.f33])
}

/// The suspended wheelset's lateral (y) and yaw (ψ) equations, the roll following the rails
/// quasi-statically (φ = σ y), each term from the wheel–rail kinematics (NOTATION.md,
/// contact mechanics; Wickens 2003 ch. 2 and 4):
///
/// - creepages per wheel (s = ±1): ξx = −s(λe y/r0 + b ψ̇/V);
///   ξy = [ẏ(c0(1 + σ r0) + σ b s0) − V c0 ψ]/V (roll rate moving the contact point);
///   the sum of the spins 2c0[ψ̇/V + (σ − κγ) y/r0] (c0, s0 = cos, sin γ0);
/// - the lateral creep forces S = −2 f22 ξy − f23 Σφ (along the contact tangents, at the
///   contact points) and the gyroscopic moment I_yy Ω ψ̇ load one wheel and unload the other by
///   ΔN (roll-moment balance, the roll inertia neglected): 2ΔN h_n + h_t (S + q ΔN) +
///   I_yy Ω ψ̇ = 0 with h_n = b c0 − r0 s0, h_t = b s0 + r0 c0, q = 2 f23 s0/(N0 r0) (the static
///   spin forces ∓f23 s0/r0 grow with the load, f23 ∝ N); ΔN acts laterally through the
///   contact angles, −2 s0 ΔN + c0 q ΔN;
/// - lateral: m ÿ = c0 S + (c0 q − 2 s0) ΔN − (2k_y + W κγ) y (W κγ: gravitational stiffness
///   of the normal loads W = m g);
/// - yaw: I ψ̈ = −2 f11 b(λe y/r0 + b ψ̇/V) + c0(2 f23 ξy − f33 Σφ) − 2 k_x d² ψ − I_yy Ω σ ẏ
///   (the last term gyroscopic, Ω = V/r0).
///
/// Returns the characteristic polynomial det [[P11, P12], [P21, P22]] in s.
fn characteristic(g: &Geometry, f: [f64; 4], v: f64) -> Poly {
    let [f11, f22, f23, f33] = f;
    let (c0, s0) = (g.gamma0.cos(), g.gamma0.sin());
    let ky = c0 * (1.0 + g.sigma * g.r0) + g.sigma * g.b * s0;
    let spin_y = (g.sigma - g.kappa_gamma) / g.r0;
    let weight = M_W * G;
    let omega = v / g.r0;
    // load transfer: lateral force = α S − β ψ̇ with S the creep-force sum
    let n0 = weight / (2.0 * c0);
    let q = 2.0 * f23 * s0 / (n0 * g.r0);
    let (hn, ht) = (g.b * c0 - g.r0 * s0, g.b * s0 + g.r0 * c0);
    let transfer = (c0 * q - 2.0 * s0) / (2.0 * hn + ht * q);
    let alpha = c0 - transfer * ht;
    let beta = transfer * I_WY * omega;
    // −α S = α[2 f22 ξy + f23 Σφ] in y and ψ
    let p11 = vec![
        2.0 * K_Y + weight * g.kappa_gamma + alpha * 2.0 * c0 * f23 * spin_y,
        alpha * 2.0 * f22 * ky / v,
        M_W,
    ];
    let p12 = vec![-alpha * 2.0 * c0 * f22, alpha * 2.0 * c0 * f23 / v + beta];
    let p21 = vec![
        2.0 * f11 * g.b * g.lambda_e / g.r0 + 2.0 * c0 * c0 * f33 * spin_y,
        -2.0 * c0 * f23 * ky / v + I_WY * omega * g.sigma,
    ];
    let p22 = vec![
        2.0 * K_X * D_AB * D_AB + 2.0 * c0 * c0 * f23,
        (2.0 * f11 * g.b * g.b + 2.0 * c0 * c0 * f33) / v,
        I_WZ,
    ];
    sub(&mul(&p11, &p22), &mul(&p12, &p21))
}

/// Hurwitz determinant of a quartic a0 + a1 s + … + a4 s⁴: positive (with all aᵢ > 0) iff
/// every root has a negative real part; zero on the boundary, where s = ±iω with
/// ω² = a1/a3.
fn hurwitz(a: &[f64]) -> f64 {
    a[3] * a[2] * a[1] - a[4] * a[1] * a[1] - a[3] * a[3] * a[0]
}

/// The speed where `charpoly(v)` leaves the Hurwitz-stable region, by a scan and bisection.
fn hurwitz_critical_speed(charpoly: impl Fn(f64) -> Poly) -> Option<(f64, f64)> {
    let stable = |v: f64| {
        let a = charpoly(v);
        a.iter().all(|c| *c > 0.0) && hurwitz(&a) > 0.0
    };
    let mut lo = 1.0;
    if !stable(lo) {
        return None;
    }
    let mut hi = lo;
    while stable(hi) {
        lo = hi;
        hi += 1.0;
        if hi > 500.0 {
            return None;
        }
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let a = charpoly(lo);
    Some((lo, (a[1] / a[3]).sqrt() / (2.0 * PI)))
}

fn critical_speed_suspended() -> Result<Outcome, Error> {
    let g = geometry(LAMBDA)?;
    let n0 = M_W * G / (2.0 * g.gamma0.cos());
    let f = creep_coefficients(&g, n0)?;
    let (v_ref, f_ref) = hurwitz_critical_speed(|v| characteristic(&g, f, v))
        .ok_or_else(|| numerical("the reference polynomial has no stability boundary"))?;
    // the textbook 2-DOF model without the small terms, for the note
    let bare = Geometry {
        sigma: 0.0,
        kappa_gamma: 0.0,
        gamma0: 0.0,
        ..g
    };
    let (v_bare, _) = hurwitz_critical_speed(|v| characteristic(&bare, [f[0], f[1], 0.0, 0.0], v))
        .ok_or_else(|| numerical("the bare polynomial has no stability boundary"))?;
    let spec = load(SUSPENDED_MODEL)?;
    let speeds: Vec<f64> = (0..=25)
        .map(|k| (50.0 + 10.0 * f64::from(k)) / 3.6)
        .collect();
    let sweep = speed_scan(&spec, &speeds, &ScanOptions::default())?;
    let crit = sweep
        .critical
        .ok_or_else(|| numerical("the engine found no critical speed in 50–300 km/h"))?;
    Ok(Outcome::from(vec![
        Check::new(
            "linear critical speed",
            crit.point.speed * 3.6,
            v_ref * 3.6,
            Tolerance::Relative(0.02),
            "km/h",
        )
        .with_note(format!(
            "engine: least-damped mode {} crossing ζ = 0 ({} linearisations)",
            crit.dominant.join(", "),
            sweep.evaluations
        )),
        Check::new(
            "hunting frequency at the critical speed",
            crit.point.frequency_hz,
            f_ref,
            Tolerance::Relative(0.02),
            "Hz",
        ),
    ])
    .with_note(format!(
        "reference inputs: N0 = {n0:.0} N per wheel, f11 = {:.4e} N, f22 = {:.4e} N, f23 = {:.4e} N m, \
         f33 = {:.4e} N m², λe = {:.5}, b = {:.4} m, σ = dφ/dy = {:.5} rad/m, κγ = {:.5} rad/m",
        f[0], f[1], f[2], f[3], g.lambda_e, g.b, g.sigma, g.kappa_gamma
    ))
    .with_note(format!(
        "Wickens' bare 2-DOF model (f11, f22 only, no roll, gravitational, spin or gyroscopic terms) gives {:.2} km/h",
        v_bare * 3.6
    )))
}

pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "stability.klingel.modes",
            "Coned wheelset, creep ×1000, no suspension: kinematic wavelength from the linearised modes",
            "Klingel 1883: L = 2π√(r0 b/λ) (Wickens 2003 §2; docs/sources.md [Klingel 1883])",
            klingel_modes,
        ),
        Case::new(
            "stability.klingel.run",
            "Coned wheelset, creep ×1000, no suspension: kinematic wavelength of a free run",
            "Klingel 1883: L = 2π√(r0 b/λ) (Wickens 2003 §2; docs/sources.md [Klingel 1883])",
            klingel_run,
        ),
        Case::new(
            "stability.critical_speed.suspended_wheelset",
            "Suspended coned wheelset: linear critical speed and hunting frequency from the engine's eigenvalues",
            "Routh–Hurwitz boundary of the hand-derived lateral/yaw equations (Wickens 2003 ch. 4; Iwnicki 2006 ch. 8)",
            critical_speed_suspended,
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Hurwitz boundary of a quartic with a known pair of imaginary roots: (s² + 4)(s² +
    /// 2αs + 1) is on the boundary for every α; shifting its damping makes it stable or not.
    #[test]
    fn hurwitz_boundary_of_a_known_quartic() {
        let q = |alpha: f64| mul(&[4.0, 0.0, 1.0], &[1.0, 2.0 * alpha, 1.0]);
        assert!(hurwitz(&q(0.3)).abs() < 1e-12);
        // (s² + 2εs + 4)(s² + 2αs + 1), ε = 1/v − 0.1: stable below v = 10
        let family = |v: f64| mul(&[4.0, 2.0 * (1.0 / v - 0.1), 1.0], &[1.0, 0.6, 1.0]);
        let (vc, f) = hurwitz_critical_speed(family).unwrap();
        assert!((vc - 10.0).abs() < 1e-9, "{vc}");
        assert!((f - 2.0 / (2.0 * PI)).abs() < 1e-6, "{f}");
    }
}
