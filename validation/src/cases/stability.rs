//! Linear stability of coned wheelsets: kinematic wavelength and linear critical speed.
//!
//! - `stability.klingel.modes`: `models/examples/klingel_wheelset.yaml` (cones λ = 0.05 on
//!   54E1 1:20, no suspension, every creep coefficient ×1000 because Klingel's kinematics are
//!   the limit of infinite creep coefficients), linearised by `engine::stability` at 10 and
//!   40 m/s, and the same wheelset with cones of λ = 0.01 and 0.005. Two references for the
//!   kinematic mode:
//!   - Klingel's L = 2π√(r0·b/λe) (Klingel 1883; Wickens 2003 §2; docs/sources.md
//!     \[Klingel 1883\]) and the same kinematics with the axle's roll rate kept,
//!     2π√(κ r0 b/λe) (`roll_rate_factor`), within 1 %, wherever they are 1 % references:
//!     where what they leave out — the roll rate, and the inertia, gyroscopic and
//!     load-transfer terms that grow as V² — moves the linear model's wavelength (below) by
//!     at most half the tolerance. The other speed–conicity pairs are in the notes, with the
//!     engine's and the model's difference from Klingel.
//!   - the linear model of the same free wheelset written out below, with the wheelset as
//!     shipped: the wavelength V/f within 0.1 % and the damping ratio within 5 %, at both
//!     speeds and every conicity.
//!
//!   b (half the contact-point distance), r_c (rolling radius), γ0, λe = ½ dΔr/dy, σ = dφ/dy,
//!   κγ = ½ d(γL − γR)/dy, η = ½ d(y_cL + y_cR)/dy and the curvatures are read from the
//!   contact table of the same profiles at y = 0 (central differences over ±0.5 mm; geometry
//!   validated by `conicity.*`); mass, inertias, spin Ω, gravity and the creep factor from the
//!   compiled model; Hertz's normal stiffness k_n = dN/dδ and Kalker's f11, f22, f23, f33 at
//!   the static load N0 = m g/(2 cos γ0) from `engine::contact` (validated by `contact.*`).
//!
//!   **The linear free wheelset** (Wickens 2003 ch. 2–4; Kalker 1967; the element's
//!   formulation, NOTATION.md): coordinates y, φ, ψ about the centred rest, M = diag(m, Ixx,
//!   Izz); per wheel s = +1 left, −1 right, c0, s0 = cos, sin γ0, R0 = V/Ω,
//!   h_t = r_c c0 + b s0, h_n = b c0 − r_c s0.
//!   - Loads: the vertical follows the track and Σ N cos γ = m g; rolling by ε = φ − σ y
//!     against the rails moves load between the wheels through Hertz's stiffness,
//!     ΔN = N_L − N0 = N0 − N_R = −k_n b c0 ε + N0 ρ_K y (ρ_K = d ln K_H/dy of the left
//!     wheel's Hertz constant at the rigid pose).
//!   - Creepages (first order): ξx = ξx0 − s(λe y/R0 + b ψ̇/V) with ξx0 = 1 − r_c/R0 (the
//!     spin's V/Ω against the table's radius); ξy = (c0 ẏ + h_t φ̇)/V − (r_c/R0) c0 ψ (the
//!     roll rate moves the contact point); spin ω = −s s0/R0 + c0[ψ̇/V + (φ − κγ y)/R0].
//!   - Kalker's linear law at each wheel's load, with the model's factor on f: Fx = −f11 ξx,
//!     Fy = −f22 ξy − f23 ω, Mz = f23 ξy − f33 ω, and f_jk → f_jk(1 + s μ_jk),
//!     μ_jk = ρ_jk y + p_jk ΔN/N0 (p = 2/3, 2/3, 1, 4/3: a, b ∝ N^{1/3}; ρ_jk the curvatures'
//!     share). The changes multiply the static forces Fx0 = −f11 ξx0, Fy0 = s f23 s0/R0,
//!     Mz0 = s f33 s0/R0: δFy = −f22 δξy − f23 δω + f23 (s0/R0) μ23,
//!     δMz = f23 δξy − f33 δω + f33 (s0/R0) μ33 (both wheels), δFx_L = −f11 δξx_L + Fx0 μ11.
//!   - The rail's force Fx x̂ + Fy t + N n (t = (0, cos γ, s sin γ), n = (0, −s sin γ, cos γ))
//!     at (0, l, −r) from the centre, with fz0 = N0 c0 + f23 s0²/R0 and
//!     T0 = s0 (f23 c0/R0 − N0) the static vertical and (±) lateral force per wheel:
//!
//!     m ÿ = 2 c0 δFy − 2 s0 ΔN − 2 κγ fz0 y (the last the gravitational stiffness);
//!
//!     Ixx φ̈ = 2 h_t δFy + 2 h_n ΔN + 2[fz0 (η − 1 − r_c κγ) + T0 (b κγ + λe)] y − 2 b T0 φ
//!     + Iyy Ω ψ̇;
//!
//!     Izz ψ̈ = 2 c0 δMz − 2 b δFx_L − 2[f33 s0² κγ/R0 + (η − 1) Fx0] y − Iyy Ω φ̇.
//!
//!   C and K are the negated coefficients of these forms (`wickens_matrices`); the eigenvalues
//!   of M s² + C s + K come from nalgebra's Schur form, independent of the engine's assembly,
//!   Jacobian and eigen-solver. What the model shows (the notes give the numbers): at speed
//!   the wheelset's lateral inertia force and gyroscopic moment, carried by the creep forces at
//!   rail level, roll it against its contacts (ε) and move load between the wheels (ΔN ∝ V²).
//!   The spin is the engine's default rolling spin Ω = V/r_c, r_c the contact's rolling radius
//!   at y = 0, so neither wheel carries a static longitudinal creepage. With the nominal spin
//!   V/r0 instead (r0 the taping-line radius) both wheels would roll with ξx0 = 1 − r_c Ω/V
//!   (of order 10⁻⁴ here) and a force Fx0 = −f11 ξx0; the load transfer changes it in
//!   opposite senses on the two wheels (the μ11 Fx0 term), a yaw moment that lengthens the
//!   wavelength about as V², relative to the yaw creep moment 2 f11 b λe y/R0 ∝ ξx0 ΔN/(N0 λe
//!   y), the same at any creep factor (the notes give the numbers). Klingel's kinematics have
//!   neither loads nor that creepage.
//!
//!   The model follows the element's first-order formulation, forces and creepages in track
//!   axes, so the damping checks test the element against that formulation. Turning the
//!   contact frames with the yaw adds terms in ψ times the static creep forces (`FreeWheelset::
//!   yawed_contact_frame`, for a note): the wavelength moves by at most 0.02 %, but the damping
//!   ratio of this wheelset, 10⁻⁴…10⁻³ at the ×1000 coefficients, changes by up to its own
//!   size; at the physical coefficients the same terms are negligible.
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
use nalgebra::{Complex, Matrix3, Matrix6, Vector3};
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
/// The speeds of the modal checks [m/s].
const MODEL_SPEEDS: [f64; 2] = [10.0, 40.0];
/// The engine's kinematic wavelength against the linear wheelset model within 0.1 %: both
/// linearise the same equations at the same point, the model's inputs differ from the
/// engine's only by the derivatives of the contact table (central differences over ±0.5 mm
/// against the element's PCHIP over its 0.1 mm grid, both second-order accurate on these
/// smooth cone-on-crown tables), and 0.1 % is a tenth of the 0.7–1.3 % that the inertia and
/// gyroscopic terms add between 10 and 40 m/s, so a model without them is outside it.
const MODEL_WAVELENGTH_TOLERANCE: f64 = 1e-3;
/// The damping ratio against the model within 5 %: ζ (10⁻⁴…10⁻³) is the residue of creep
/// terms some 10³ times larger, so the 10⁻⁶-relative differences of the inputs can move it
/// by about 1 %; a sign error of the gyroscopic or load-transfer terms moves it by far more.
const MODEL_DAMPING_TOLERANCE: f64 = 0.05;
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
    /// ½ d(y_c,L + y_c,R)/dy: how far the contact points move with the wheelset.
    eta: f64,
    /// The left wheel's relative curvatures [A, B] at y = −h, 0, +h, and h [m].
    curv_left: [[f64; 2]; 3],
    h: f64,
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
        eta: 0.5 * (d(&l.y_track) + d(&r.y_track)),
        curv_left: std::array::from_fn(|k| {
            [
                0.5 * l.curvature_rolling[k],
                0.5 * (l.curvature_wheel[k] + l.curvature_rail[k]),
            ]
        }),
        h,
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

/// The least-damped oscillatory mode's wavelength V/f [m] and damping ratio at `v`.
fn kinematic_wavelength(spec: &Spec, v: f64) -> Result<(f64, f64), Error> {
    let model = engine::compile::compile(&spec_at_speed(spec, v))?;
    let modes = modes_of(&linearise(&model)?)?;
    let m = least_damped(&modes, 0.01)
        .ok_or_else(|| numerical(format!("no oscillatory mode at {v} m/s")))?;
    Ok((v / m.damped_frequency_hz, m.damping_ratio))
}

/// The free wheelset's parameters as the compiled model has them at one speed: mass [kg],
/// inertias [kg m²], spin Ω [rad/s], speed [m/s], gravity [m/s²], and the factor on Kalker's
/// coefficients (the element's `creep_scale`); and whether the model turns the static contact
/// forces and creepages with the yaw (not the element's formulation; for a note only).
#[derive(Debug, Clone, Copy)]
struct FreeWheelset {
    mass: f64,
    ixx: f64,
    iyy: f64,
    izz: f64,
    omega: f64,
    speed: f64,
    gravity: f64,
    creep_scale: f64,
    yawed_contact_frame: bool,
}

/// A number in the model file: a literal, or a parameter holding one.
fn spec_number(spec: &Spec, text: &str) -> Result<f64, Error> {
    let t = text.trim();
    let t = spec
        .parameters
        .iter()
        .find(|p| p.name.value == t)
        .map_or(t, |p| p.value.text.trim());
    t.parse()
        .map_err(|_| numerical(format!("'{text}' is not a number in the model")))
}

fn free_wheelset(spec: &Spec, v: f64) -> Result<FreeWheelset, Error> {
    let model = engine::compile::compile(&spec_at_speed(spec, v))?;
    let ws = model
        .bodies
        .iter()
        .find(|b| b.name == "ws")
        .ok_or_else(|| numerical("no body ws"))?;
    let creep_scale = spec
        .elements
        .iter()
        .find_map(|e| match &e.kind {
            ElementKindSpec::WheelRail(w) => Some(w.creep_scale.as_ref()),
            _ => None,
        })
        .ok_or_else(|| numerical("no wheel_rail element"))?
        .map_or(Ok(1.0), |e| spec_number(spec, &e.text))?;
    Ok(FreeWheelset {
        mass: ws.mass,
        ixx: ws.inertia[0][0],
        iyy: ws.inertia[1][1],
        izz: ws.inertia[2][2],
        omega: ws.spin,
        speed: model.speed,
        gravity: model.gravity,
        creep_scale,
        yawed_contact_frame: false,
    })
}

/// A linear form in the coordinates and rates (y, φ, ψ, ẏ, φ̇, ψ̇).
#[derive(Debug, Clone, Copy, Default)]
struct Lin([f64; 6]);

const Y: usize = 0;
const PHI: usize = 1;
const PSI: usize = 2;
const Y_DOT: usize = 3;
const PHI_DOT: usize = 4;
const PSI_DOT: usize = 5;

impl Lin {
    fn of(k: usize, c: f64) -> Self {
        let mut l = Self::default();
        l.0[k] = c;
        l
    }
}

impl std::ops::Add for Lin {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self(std::array::from_fn(|k| self.0[k] + o.0[k]))
    }
}

impl std::ops::Mul<f64> for Lin {
    type Output = Self;
    fn mul(self, c: f64) -> Self {
        Self(self.0.map(|x| x * c))
    }
}

/// The contact of one wheel at rest on the centred wheelset: Kalker's f11, f22 [N],
/// f23 [N m], f33 [N m²] at the static load (×`creep_scale`), the normal stiffness dN/dδ
/// [N/m], and the log-derivatives along y at that load of the left wheel's Hertz constant
/// K_H (N = K_H δ^{3/2}) and of its four coefficients [1/m] (the curvatures change with y).
struct WheelContact {
    f: [f64; 4],
    k_n: f64,
    rho_k: f64,
    rho_f: [f64; 4],
}

fn wheel_contact(g: &Geometry, n0: f64, creep_scale: f64) -> Result<WheelContact, Error> {
    let mat = Material::steel();
    let at = |k: usize| -> Result<(f64, [f64; 4], f64), Error> {
        let [a, b] = g.curv_left[k];
        let shape = HertzTable::global().shape(a, b).map_err(numerical)?;
        let hz = shape.contact(n0, &mat);
        let c = KalkerTable::new(mat.poisson).creep_coefficients(hz.a, hz.b, mat.shear);
        Ok((
            shape.hertz_constant(&mat),
            [c.f11, c.f22, c.f23, c.f33],
            hz.stiffness,
        ))
    };
    let (k_lo, f_lo, _) = at(0)?;
    let (_, f0, k_n) = at(1)?;
    let (k_hi, f_hi, _) = at(2)?;
    let dlog = |lo: f64, hi: f64| (hi / lo).ln() / (2.0 * g.h);
    Ok(WheelContact {
        f: f0.map(|x| x * creep_scale),
        k_n,
        rho_k: dlog(k_lo, k_hi),
        rho_f: std::array::from_fn(|j| dlog(f_lo[j], f_hi[j])),
    })
}

/// Exponents of Kalker's coefficients on the normal load at a fixed Hertz shape (a, b ∝ N^{1/3};
/// f11, f22 ∝ ab, f23 ∝ (ab)^{3/2}, f33 ∝ (ab)²).
const LOAD_EXPONENTS: [f64; 4] = [2.0 / 3.0, 2.0 / 3.0, 1.0, 4.0 / 3.0];

/// Mass, damping and stiffness matrices of the free wheelset's lateral y, roll φ and yaw ψ at
/// the centred position, M q̈ + C q̇ + K q = 0 (the equations in the module documentation).
fn wickens_matrices(
    g: &Geometry,
    w: &FreeWheelset,
    wc: &WheelContact,
) -> (Matrix3<f64>, Matrix3<f64>, Matrix3<f64>) {
    let (c0, s0) = (g.gamma0.cos(), g.gamma0.sin());
    let (v, r_nom) = (w.speed, w.speed / w.omega);
    let n0 = static_load(g, w);
    let [f11, f22, f23, f33] = wc.f;
    let h_t = g.r0 * c0 + g.b * s0;
    let h_n = g.b * c0 - g.r0 * s0;
    // load transfer ΔN = N_L − N0 from the roll against the rails, ε = φ − σ y, and from
    // the Hertz constants' change with y at the rigid pose
    let dn =
        Lin::of(Y, n0 * wc.rho_k + wc.k_n * g.b * c0 * g.sigma) + Lin::of(PHI, -wc.k_n * g.b * c0);
    // relative change of the left wheel's coefficient j (the right's is its negative)
    let mu = |j: usize| Lin::of(Y, wc.rho_f[j]) + dn * (LOAD_EXPONENTS[j] / n0);
    // creepages, the same on both wheels (ξx: the left wheel's, the right's its negative)
    let xi_y =
        Lin::of(Y_DOT, c0 / v) + Lin::of(PHI_DOT, h_t / v) + Lin::of(PSI, -c0 * g.r0 / r_nom);
    let spin = Lin::of(PSI_DOT, c0 / v)
        + Lin::of(PHI, c0 / r_nom)
        + Lin::of(Y, -c0 * g.kappa_gamma / r_nom);
    let xi_x = Lin::of(Y, -g.lambda_e / r_nom) + Lin::of(PSI_DOT, -g.b / v);
    // static longitudinal creep force: the table's rolling radius against the spin's V/Ω
    let xi_x0 = 1.0 - g.r0 / r_nom;
    let fx0 = -f11 * xi_x0;
    // creep-force changes (lateral, spin moment: both wheels; longitudinal: the left wheel)
    let fy = xi_y * (-f22) + spin * (-f23) + mu(2) * (f23 * s0 / r_nom);
    let mz = xi_y * f23 + spin * (-f33) + mu(3) * (f33 * s0 / r_nom);
    let fx = xi_x * (-f11) + mu(0) * fx0;
    // static vertical and lateral force per wheel along the track axes (lateral ± on L/R)
    let fz0 = n0 * c0 + f23 * s0 * s0 / r_nom;
    let t0 = s0 * (f23 * c0 / r_nom - n0);
    let q_y = fy * (2.0 * c0) + Lin::of(Y, -2.0 * g.kappa_gamma * fz0) + dn * (-2.0 * s0);
    let q_phi = fy * (2.0 * h_t)
        + dn * (2.0 * h_n)
        + Lin::of(
            Y,
            2.0 * fz0 * (g.eta - 1.0 - g.r0 * g.kappa_gamma)
                + 2.0 * t0 * (g.b * g.kappa_gamma + g.lambda_e),
        )
        + Lin::of(PHI, -2.0 * g.b * t0)
        + Lin::of(PSI_DOT, w.iyy * w.omega);
    let q_psi = mz * (2.0 * c0)
        + Lin::of(
            Y,
            -2.0 * f33 * s0 * s0 * g.kappa_gamma / r_nom - 2.0 * (g.eta - 1.0) * fx0,
        )
        + fx * (-2.0 * g.b)
        + Lin::of(PHI_DOT, -w.iyy * w.omega);
    let [q_y, q_phi, q_psi] = if w.yawed_contact_frame {
        // the contact frames turned by ψ: the static forces (Fx0 along the wheel's heading,
        // the static lateral force ±T0 and the spin moment along its axes) and the creepage
        // ξy = (v · t)/V, whose t now has −ψ c0 along x, −ψ c0 ξx0 with the static ξx0
        let d_xi_y = -c0 * xi_x0;
        [
            q_y + Lin::of(PSI, 2.0 * fx0 - 2.0 * c0 * f22 * d_xi_y),
            q_phi
                + Lin::of(
                    PSI,
                    2.0 * g.r0 * fx0 - 2.0 * h_t * f22 * d_xi_y + 2.0 * f33 * s0 * s0 / r_nom,
                ),
            q_psi + Lin::of(PSI, 2.0 * g.b * t0 + 2.0 * c0 * f23 * d_xi_y),
        ]
    } else {
        [q_y, q_phi, q_psi]
    };
    let q = [q_y, q_phi, q_psi];
    let mass = Matrix3::from_diagonal(&Vector3::new(w.mass, w.ixx, w.izz));
    let damping = Matrix3::from_fn(|i, j| -q[i].0[3 + j]);
    let stiffness = Matrix3::from_fn(|i, j| -q[i].0[j]);
    (mass, damping, stiffness)
}

/// The static load of one wheel, N0 = m g/(2 cos γ0).
fn static_load(g: &Geometry, w: &FreeWheelset) -> f64 {
    w.mass * w.gravity / (2.0 * g.gamma0.cos())
}

/// The eigenvalues s of M s² + C s + K from the first-order state matrix (nalgebra's real
/// Schur form, not the engine's solver).
fn wickens_eigenvalues(
    g: &Geometry,
    w: &FreeWheelset,
    wc: &WheelContact,
) -> Result<Vec<Complex<f64>>, Error> {
    let (m, c, k) = wickens_matrices(g, w, wc);
    let m_inv = m
        .try_inverse()
        .ok_or_else(|| numerical("singular mass matrix"))?;
    let (mk, mc) = (-(m_inv * k), -(m_inv * c));
    let a = Matrix6::from_fn(|i, j| match (i < 3, j < 3) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - 3 == i)),
        (false, true) => mk[(i - 3, j)],
        (false, false) => mc[(i - 3, j - 3)],
    });
    Ok(a.complex_eigenvalues().iter().copied().collect())
}

/// The model's least-damped oscillatory mode: wavelength V/f [m] and damping ratio.
fn wickens_kinematic(g: &Geometry, w: &FreeWheelset) -> Result<(f64, f64), Error> {
    let wc = wheel_contact(g, static_load(g, w), w.creep_scale)?;
    least_damped_wavelength(&wickens_eigenvalues(g, w, &wc)?, w.speed)
}

/// The least-damped oscillatory eigenvalue's wavelength V/f [m] and damping ratio.
fn least_damped_wavelength(eigenvalues: &[Complex<f64>], v: f64) -> Result<(f64, f64), Error> {
    let s = eigenvalues
        .iter()
        .filter(|s| s.im > 0.0)
        .max_by(|a, b| (a.re / a.norm()).total_cmp(&(b.re / b.norm())))
        .ok_or_else(|| numerical("the linear wheelset model has no oscillatory mode"))?;
    Ok((2.0 * PI * v / s.im, -s.re / s.norm()))
}

fn klingel_modes() -> Result<Outcome, Error> {
    let mut checks = Vec::new();
    let mut notes = Vec::new();
    for lambda in [LAMBDA, 0.01, 0.005] {
        let g = geometry(lambda)?;
        let spec = klingel_spec(lambda)?;
        let kappa = roll_rate_factor(&g);
        let planar = klingel_wavelength(&g);
        let klingel = [
            ("kinematic wavelength V/f", "Klingel", planar),
            (
                "V/f",
                "Klingel with the roll rate, 2π√(κ r0 b/λe)",
                planar * kappa.sqrt(),
            ),
        ];
        let mut yawed = Vec::new();
        for v in MODEL_SPEEDS {
            let (l, z) = kinematic_wavelength(&spec, v)?;
            let w = free_wheelset(&spec, v)?;
            let (l_model, z_model) = wickens_kinematic(&g, &w)?;
            let (l_yawed, z_yawed) = wickens_kinematic(
                &g,
                &FreeWheelset {
                    yawed_contact_frame: true,
                    ..w
                },
            )?;
            yawed.push(format!(
                "V/f = {l_yawed:.3} m ({:+.3} %), ζ = {z_yawed:.3e} at {v} m/s",
                100.0 * (l_yawed / l_model - 1.0)
            ));
            // Klingel's kinematics are a 1 % reference where what they leave out (the roll
            // rate, the inertia and gyroscopic terms, the load transfer), measured on the
            // linear model, moves the wavelength by at most half the tolerance
            for (quantity, name, reference) in klingel {
                let left_out = l_model / reference - 1.0;
                if left_out.abs() <= 0.5 * KLINGEL_TOLERANCE {
                    checks.push(Check::new(
                        format!("λ = {lambda}: {quantity} at {v} m/s vs {name}"),
                        l,
                        reference,
                        Tolerance::Relative(KLINGEL_TOLERANCE),
                        "m",
                    ));
                } else {
                    notes.push(format!(
                        "λ = {lambda}, {v} m/s: V/f = {l:.3} m against {name} {reference:.3} m \
                         ({:+.2} %): not a check, because the terms Klingel's kinematics leave \
                         out move the linear model's wavelength by {:+.2} % from it, more than \
                         half the 1 % tolerance",
                        100.0 * (l / reference - 1.0),
                        100.0 * left_out
                    ));
                }
            }
            checks.push(Check::new(
                format!("λ = {lambda}: V/f at {v} m/s vs the linear wheelset model"),
                l,
                l_model,
                Tolerance::Relative(MODEL_WAVELENGTH_TOLERANCE),
                "m",
            ));
            checks.push(Check::new(
                format!("λ = {lambda}: damping ratio at {v} m/s vs the linear wheelset model"),
                z,
                z_model,
                Tolerance::Relative(MODEL_DAMPING_TOLERANCE),
                "-",
            ));
        }
        // what the growth with speed comes from, on the model alone
        let w = free_wheelset(&spec, MODEL_SPEEDS[1])?;
        let (full, _) = wickens_kinematic(&g, &w)?;
        let (no_gyro, _) = wickens_kinematic(&g, &FreeWheelset { iyy: 0.0, ..w })?;
        let (creep_10, _) = wickens_kinematic(
            &g,
            &FreeWheelset {
                creep_scale: 10.0,
                ..w
            },
        )?;
        // the nominal spin V/r0 (taping-line radius) instead of the rolling spin
        let nominal_spin = FreeWheelset {
            omega: w.speed / R0,
            ..w
        };
        let (nominal, _) = wickens_kinematic(&g, &nominal_spin)?;
        let xi_x0 = 1.0 - g.r0 / R0;
        let f11 = wheel_contact(&g, static_load(&g, &w), w.creep_scale)?.f[0];
        notes.push(format!(
            "λ = {lambda}: the linear model at {} m/s gives V/f = {full:.3} m ({:+.2} % from \
             Klingel with the roll rate); without its gyroscopic terms (Iyy = 0) {no_gyro:.3} m; \
             with the creep coefficients ×10 instead of ×{} {creep_10:.3} m; with the nominal \
             spin V/r0 (r0 = {R0} m) instead of the rolling spin V/r_c (r_c = {:.5} m) \
             {nominal:.3} m ({:+.2} %). The nominal spin leaves a static longitudinal creepage \
             ξx0 = 1 − r_c/r0 = {xi_x0:.3e} on both wheels (a creep force f11 ξx0 = {:.0} kN per \
             wheel at the ×{} coefficients); the load moved between the wheels by the inertial \
             and gyroscopic roll moments changes that force (f11 ∝ N^(2/3)) in opposite senses \
             on the two wheels, a yaw moment that lengthens the wavelength",
            MODEL_SPEEDS[1],
            100.0 * (full / klingel[1].2 - 1.0),
            w.creep_scale,
            g.r0,
            100.0 * (nominal / klingel[1].2 - 1.0),
            f11 * xi_x0 * 1e-3,
            w.creep_scale,
        ));
        notes.push(format!(
            "λ = {lambda}: the element, and the model with it, writes the contact forces and \
             creepages in track axes; turned with the yaw, the static creep forces (Fx0, the \
             lateral ±f23 s0/R0) add first-order terms in ψ, with which the model gives {}: \
             the wavelength barely moves, the small damping ratio does (the longitudinal shift \
             of a yawed wheel's contact point, whose moment is about r0 tan γ0/b of the turned \
             lateral force's, is left out here too)",
            yawed.join(", ")
        ));
        notes.push(geometry_note(&g, lambda, kappa));
    }
    let mut out = Outcome::from(checks);
    out.notes = notes;
    Ok(out)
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
            "Klingel 1883: L = 2π√(r0 b/λ) (Wickens 2003 §2; docs/sources.md [Klingel 1883]); the hand-derived linear free wheelset with roll, inertia, gyroscopic and load-transfer terms (Wickens 2003 ch. 2–4)",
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

    /// The linear wheelset model in Klingel's limit: level treads (γ0 = 0, no roll with y, no
    /// gravitational stiffness), no spin creep, rigid normal contact, a light wheelset and
    /// large f11, f22: its kinematic mode rolls on 2π√(r0 b/λe), undamped.
    #[test]
    fn linear_wheelset_model_in_klingel_limit() {
        let g = Geometry {
            lambda_e: 0.05,
            b: 0.75,
            r0: 0.45,
            gamma0: 0.0,
            sigma: 0.0,
            kappa_gamma: 0.0,
            a_curv: 1.0,
            b_curv: 1.0,
            eta: 0.0,
            curv_left: [[1.0; 2]; 3],
            h: 5e-4,
        };
        let w = FreeWheelset {
            mass: 20.0,
            ixx: 10.0,
            iyy: 0.0,
            izz: 10.0,
            omega: 20.0 / 0.45,
            speed: 20.0,
            gravity: 9.81,
            creep_scale: 1.0,
            yawed_contact_frame: false,
        };
        let wc = WheelContact {
            f: [1e10, 1e10, 0.0, 0.0],
            k_n: 1e15,
            rho_k: 0.0,
            rho_f: [0.0; 4],
        };
        let (l, z) =
            least_damped_wavelength(&wickens_eigenvalues(&g, &w, &wc).unwrap(), 20.0).unwrap();
        let klingel = klingel_wavelength(&g);
        assert!((l / klingel - 1.0).abs() < 1e-5, "{l} vs {klingel}");
        assert!(z.abs() < 1e-5, "{z}");
    }
}
