//! An independent linear model of the Corail on cones (`models/examples/corail_cone.yaml`)
//! against the engine's linearisation of the same file, mode by mode, and the two linear
//! critical speeds.
//!
//! **The hand model.** 27 coordinates, named as the engine's DOF table names them: car body
//! and both bogie frames in y, z, roll, pitch, yaw; the four wheelsets in y, roll, yaw (their
//! vertical follows the ideal track). M q̈ + C(V) q̇ + K(V) q = 0 about the centred rest:
//! - bodies: M = diag(m, m, m, Ixx, Iyy, Izz) per body, restricted to its free coordinates;
//! - suspension: every spring and damper acts between two attachment points, each displaced
//!   by u + θ × r from its nominal position (r from the body's centre of gravity, small
//!   rotations; Wickens 2003 ch. 5, rigid-body suspension kinematics), so with B the 3 × n map
//!   from q to the relative displacement, K += Bᵀ diag(k) B and C += Bᵀ diag(c) B; the
//!   anti-roll bar is a torsion spring on the relative roll of frame and car body; the lateral
//!   bump stops sit inside their 25 mm play at the centred rest and add nothing;
//! - wheel–rail contact on constant-conicity wheels (Wickens 2003 ch. 2, contact geometry, and
//!   ch. 4, the linearised wheelset; Kalker 1967 for the creep law), per wheelset, wheel s = +1
//!   left, −1 right, c0, s0 = cos, sin γ0, h_t = r c0 + b s0, h_n = b c0 − r s0:
//!   - creepages ξx = −s(λe y/r + b ψ̇/V), ξy = (c0 ẏ + h_t φ̇)/V − c0 ψ and spin
//!     ω = −s s0/r + c0[ψ̇/V + (φ − κγ y)/r] (the wheel rolls at Ω = V/r, r its centred
//!     rolling radius, so ξx has no static part);
//!   - Kalker's linear law Fx = −f11 ξx, Fy = −f22 ξy − f23 ω, Mz = f23 ξy − f33 ω; the static
//!     spin forces Fy0 = s f23 s0/r, Mz0 = s f33 s0/r grow with the wheel's load as f23 ∝ N,
//!     f33 ∝ N^{4/3} (the ellipse's semi-axes ∝ N^{1/3}; Johnson 1985 §4.2);
//!   - the wheelset rolls against its contacts by ε = φ − σ y, which moves load from one
//!     wheel to the other through Hertz's normal stiffness, ΔN = −k_n b c0 ε;
//!   - the rail's force Fx x̂ + Fy t + N n (t = (0, c0, s s0), n = (0, −s s0, c0)) at
//!     (0, s b, −r): lateral c0 ΣFy − 2 s0 ΔN, roll h_t ΣFy + 2 h_n ΔN, yaw c0 ΣMz − b ΣsFx;
//!     the static loads turning with the contact angle and moving with the contact points
//!     give the gravitational terms −2 κγ fz0 y (lateral), 2[fz0(η − 1 − r κγ) +
//!     T0(b κγ + λe)] y − 2 b T0 φ (roll) and −2 f33 s0² κγ y/r (yaw), fz0 = N0 c0 + Fy0 s s0,
//!     T0 = s(Fy0 c0 − s N0 s0) (Wickens 2003 ch. 2, gravitational stiffness);
//!   - gyroscopic moments of the spinning axle: roll +Iyy Ω ψ̇, yaw −Iyy Ω φ̇ (Wickens 2003
//!     ch. 4).
//!
//! **What the model takes from the engine**: the centred contact of cone(0.010) on 54E1 1:20
//! — its rolling radius r, half contact distance b, contact angle γ0, λe = ½ dΔr/dy,
//! σ = dφ/dy, κγ = ½ d(γL − γR)/dy, η = ½ d(y_cL + y_cR)/dy and the relative curvatures, by
//! central differences over ±0.5 mm of `engine::contact::table` (validated by the
//! `conicity.*` cases) — and Hertz's k_n and Kalker's f11…f33 at the static load from
//! `engine::contact::{hertz, kalker}` (validated by `contact.*`). Everything else — the
//! parameters (written below with the line of the model file they come from), the
//! static loads, the matrices, the eigen-solution (nalgebra's Schur form) and the
//! critical-speed bisection — is written here, without the engine's assembly, Jacobian or
//! eigen-solver.
//!
//! **The comparison** at 114 and 200 km/h: every oscillatory mode of the hand model is matched
//! with the engine mode of the largest modal assurance criterion among those within 20 % in
//! frequency not matched yet (the two bogies give pairs of modes at nearly one frequency, whose
//! shapes are any combination within the pair); each matched pair within 1 % in damped frequency and 0.01 in damping ratio, and
//! the linear critical speeds within 1 %. The tolerances are the task's, chosen before any
//! result was seen.

use std::f64::consts::PI;

use engine::contact::command::{ProfileOptions, ProfileSource};
use engine::contact::geometry::{ContactGeometry, LEFT, RIGHT};
use engine::contact::hertz::{HertzTable, Material};
use engine::contact::kalker::KalkerTable;
use engine::contact::table::{ContactTable, LateralGrid};
use engine::mechanics::Kinematics;
use engine::stability::{linearise, modes_of, spec_at_speed, speed_scan};
use engine_tests::repo_path;
use nalgebra::{Complex, DMatrix};

// ---- parameters of models/examples/corail_cone.yaml (line numbers of that file)
const M_W: f64 = 2000.0; // line 47, m_w [kg]
const IWX: f64 = 980.0; // line 48, Iwx [kg m²]
const IWY: f64 = 84.0; // line 49, Iwy [kg m²]
const IWZ: f64 = 980.0; // line 50, Iwz [kg m²]
const R0: f64 = 0.445; // line 51, r0 [m]
const M_F: f64 = 2615.0; // line 54, m_f [kg]
const IFX: f64 = 1722.0; // line 55
const IFY: f64 = 1476.0; // line 56
const IFZ: f64 = 3067.0; // line 57
const H_F: f64 = 0.60; // line 58, frame CoG height [m]
const M_C: f64 = 32000.0; // line 61, m_c [kg]
const ICX: f64 = 56800.0; // line 62
const ICY: f64 = 1.97e6; // line 63
const ICZ: f64 = 1.97e6; // line 64
const H_C: f64 = 1.80; // line 65, car-body CoG height [m]
const A: f64 = 19.0 / 2.0; // line 68, a = 19.0 / 2 [m]
const C_WB: f64 = 2.56 / 2.0; // line 70, c = 2.56 / 2 [m]
const B1: f64 = 1.0; // line 71
const B2: f64 = 1.0; // line 72
const H2: f64 = 0.8275; // line 73, secondary height [m]
const K1: [f64; 3] = [31.391e6, 3.884e6, 1.220e6]; // lines 79-81, k1x, k1y, k1z [N/m]
const C1: [f64; 3] = [0.0, 0.0, 4e3]; // line 82 and the element's damping [0, 0, c1z]
const K2: [f64; 3] = [160e3, 160e3, 430e3]; // lines 85-87, k2x, k2y, k2z [N/m]
const C2: [f64; 3] = [0.0, 32e3, 20e3]; // lines 88-89, damping [0, c2y, c2z] [N s/m]
const K_ARB: f64 = 940e3; // line 90, anti-roll bar per bogie [N m/rad]
const GAUGE: f64 = 1.435; // line 95
const FLANGE_BACK: f64 = 1.360; // line 96
const LAMBDA: f64 = 0.010; // lines 168 and 171, cone(0.010)
/// Standard gravity (3rd CGPM 1901); the model sets no other.
const G: f64 = 9.80665;

/// Coordinates of a body: x, y, z, roll, pitch, yaw.
const Y: usize = 1;
const Z: usize = 2;
const ROLL: usize = 3;
const PITCH: usize = 4;
const YAW: usize = 5;
const COORD_NAMES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

/// A rigid body of the hand model.
struct Body {
    name: &'static str,
    mass: f64,
    inertia: [f64; 3],
    free: &'static [usize],
}

const BODY_FREE: &[usize] = &[Y, Z, ROLL, PITCH, YAW];
const WHEELSET_FREE: &[usize] = &[Y, ROLL, YAW];

/// The centred contact of one wheel of cone(0.010) on 54E1 1:20 and its mechanics.
#[derive(Debug, Clone, Copy)]
struct Contact {
    /// rolling radius r, half contact distance b [m], contact angle γ0 [rad]
    r: f64,
    b: f64,
    gamma0: f64,
    /// λe = ½ dΔr/dy, σ = dφ/dy [rad/m], κγ = ½ d(γL − γR)/dy [rad/m], η = ½ d(y_cL + y_cR)/dy
    lambda_e: f64,
    sigma: f64,
    kappa_gamma: f64,
    eta: f64,
    /// static normal load per wheel [N], Hertz normal stiffness dN/dδ [N/m]
    n0: f64,
    k_n: f64,
    /// Kalker's f11, f22 [N], f23 [N m], f33 [N m²]
    f: [f64; 4],
}

fn numerical(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The contact of the model's wheel pair (corail_cone.yaml lines 166-171: cone(0.010), 54E1,
/// 1:20, gauge, flange backs, radius r0) at y = 0, and Kalker's coefficients at the static
/// load of one wheel.
fn centred_contact() -> Result<Contact, String> {
    let cone = ProfileSource::parse(&format!("cone({LAMBDA})"));
    let rail = ProfileSource::parse("54E1");
    let opts = ProfileOptions {
        wheel: [cone.clone(), cone],
        rail: [rail.clone(), rail],
        inclination: (1.0_f64 / 20.0).atan(),
        gauge: Some(GAUGE),
        flange_back: FLANGE_BACK,
        radius: [R0; 2],
        roll: true,
        ..ProfileOptions::default()
    };
    let h = 5e-4;
    let geom =
        ContactGeometry::new(&opts.setup().map_err(|e| e.render())?).map_err(|e| e.render())?;
    let t = ContactTable::compute(&geom, &LateralGrid::new(-h, h, h).map_err(|e| e.render())?)
        .map_err(|e| e.render())?;
    assert!(t.len() == 3 && t.y[1].abs() < 1e-12, "unexpected grid");
    let d = |v: &[f64]| (v[2] - v[0]) / (2.0 * h);
    let (l, rt) = (&t.wheels[LEFT], &t.wheels[RIGHT]);
    let gamma0 = 0.5 * (l.gamma[1] + rt.gamma[1]);
    // Static load: the wheelset's vertical equilibrium with a quarter of the car body and half
    // a frame on it (fore-aft symmetry), Σ N cos γ0 = W.
    let w = (M_W + M_F / 2.0 + M_C / 4.0) * G;
    let n0 = w / (2.0 * gamma0.cos());
    // Relative curvatures (NOTATION.md, contact mechanics): A rolling, B lateral.
    let a_curv = 0.5 * l.curvature_rolling[1];
    let b_curv = 0.5 * (l.curvature_wheel[1] + l.curvature_rail[1]);
    let mat = Material::steel();
    let hz = HertzTable::global()
        .shape(a_curv, b_curv)
        .map_err(numerical)?
        .contact(n0, &mat);
    let c = KalkerTable::new(mat.poisson).creep_coefficients(hz.a, hz.b, mat.shear);
    Ok(Contact {
        r: 0.5 * (l.radius[1] + rt.radius[1]),
        b: 0.5 * (l.y_track[1] - rt.y_track[1]),
        gamma0,
        lambda_e: 0.5 * d(&t.delta_r),
        sigma: d(&t.roll),
        kappa_gamma: 0.5 * (d(&l.gamma) - d(&rt.gamma)),
        eta: 0.5 * (d(&l.y_track) + d(&rt.y_track)),
        n0,
        k_n: hz.stiffness,
        f: [c.f11, c.f22, c.f23, c.f33],
    })
}

/// The hand model: bodies, coordinate names and the speed-independent M and suspension K, C.
struct Vehicle {
    bodies: Vec<Body>,
    /// (body, coordinate) of every degree of freedom
    dofs: Vec<(usize, usize)>,
    names: Vec<String>,
    /// nominal longitudinal position of each body's centre [m] (for the attachment points)
    wheelsets: Vec<usize>,
    contact: Contact,
    /// Add the geometric stiffness of the springs' static loads (exact rotations).
    geometric: bool,
}

impl Vehicle {
    fn new(contact: Contact) -> Self {
        let carbody = Body {
            name: "carbody",
            mass: M_C,
            inertia: [ICX, ICY, ICZ],
            free: BODY_FREE,
        };
        let frame = |name| Body {
            name,
            mass: M_F,
            inertia: [IFX, IFY, IFZ],
            free: BODY_FREE,
        };
        let ws = |name| Body {
            name,
            mass: M_W,
            inertia: [IWX, IWY, IWZ],
            free: WHEELSET_FREE,
        };
        // corail_cone.yaml: the car body, then the instances front (x = a) and rear (x = −a)
        let bodies = vec![
            carbody,
            frame("front.frame"),
            ws("front.ws1"),
            ws("front.ws2"),
            frame("rear.frame"),
            ws("rear.ws1"),
            ws("rear.ws2"),
        ];
        let mut dofs = Vec::new();
        let mut names = Vec::new();
        for (i, b) in bodies.iter().enumerate() {
            for &k in b.free {
                dofs.push((i, k));
                names.push(format!("{}.{}", b.name, COORD_NAMES[k]));
            }
        }
        Self {
            bodies,
            dofs,
            names,
            wheelsets: vec![2, 3, 5, 6],
            contact,
            geometric: false,
        }
    }

    fn n(&self) -> usize {
        self.dofs.len()
    }

    /// Index of (body, coordinate) among the DOFs.
    fn dof(&self, body: usize, coord: usize) -> Option<usize> {
        self.dofs.iter().position(|&d| d == (body, coord))
    }

    /// 3 × n map from q to the displacement u + θ × r of the point r (from the centre of
    /// gravity) of `body` (small rotations: θ × r = −r × θ).
    fn point_map(&self, body: usize, r: [f64; 3]) -> DMatrix<f64> {
        let mut p = DMatrix::zeros(3, self.n());
        // θ × r for θ = e_roll, e_pitch, e_yaw
        let rot = [[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]];
        for (j, &(b, k)) in self.dofs.iter().enumerate() {
            if b != body {
                continue;
            }
            if k < 3 {
                p[(k, j)] = 1.0;
            } else {
                for i in 0..3 {
                    p[(i, j)] = rot[k - 3][i];
                }
            }
        }
        p
    }

    fn mass(&self) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.n(), self.n());
        for (j, &(b, k)) in self.dofs.iter().enumerate() {
            let body = &self.bodies[b];
            m[(j, j)] = if k < 3 {
                body.mass
            } else {
                body.inertia[k - 3]
            };
        }
        m
    }

    /// Suspension stiffness and damping (corail_cone.yaml lines 128-152).
    fn suspension(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n();
        let (mut k, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        let mut spring =
            |from: (usize, [f64; 3]), to: (usize, [f64; 3]), kk: [f64; 3], cc: [f64; 3]| {
                // relative displacement of the `to` point from the `from` point
                let bmat = self.point_map(to.0, to.1) - self.point_map(from.0, from.1);
                let kd = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&kk));
                let cd = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&cc));
                k += bmat.transpose() * kd * &bmat;
                c += bmat.transpose() * cd * &bmat;
            };
        for (frame, ws1, ws2, x) in [(1, 2, 3, A), (4, 5, 6, -A)] {
            for side in [1.0, -1.0] {
                // primary: wheelset axlebox (0, ±b1, 0) to the frame at (±c, ±b1, r0 − h_f)
                spring(
                    (ws1, [0.0, side * B1, 0.0]),
                    (frame, [C_WB, side * B1, R0 - H_F]),
                    K1,
                    C1,
                );
                spring(
                    (ws2, [0.0, side * B1, 0.0]),
                    (frame, [-C_WB, side * B1, R0 - H_F]),
                    K1,
                    C1,
                );
                // secondary: frame (0, ±b2, h2 − h_f) to car body (x, ±b2, h2 − h_c)
                spring(
                    (frame, [0.0, side * B2, H2 - H_F]),
                    (0, [x, side * B2, H2 - H_C]),
                    K2,
                    C2,
                );
            }
        }
        // anti-roll bar: k_arb on the roll of the car body relative to each frame
        for frame in [1, 4] {
            let (i, j) = (self.dof(frame, ROLL).unwrap(), self.dof(0, ROLL).unwrap());
            k[(i, i)] += K_ARB;
            k[(j, j)] += K_ARB;
            k[(i, j)] -= K_ARB;
            k[(j, i)] -= K_ARB;
        }
        (k, c)
    }

    /// The contact's stiffness and damping on one wheelset's (y, roll, yaw) at speed `v`:
    /// generalised force Q = −K3 q − C3 q̇ (see the module documentation for each term).
    fn contact_matrices(&self, v: f64) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
        let k = self.contact;
        let [f11, f22, f23, f33] = k.f;
        let (c0, s0) = (k.gamma0.cos(), k.gamma0.sin());
        let (r, b) = (k.r, k.b);
        let h_t = r * c0 + b * s0;
        let h_n = b * c0 - r * s0;
        let omega = v / r;
        // linear forms over (y, φ, ψ) for the positions (q) and rates (v)
        let xi_y_q = [0.0, 0.0, -c0];
        let xi_y_v = [c0 / v, h_t / v, 0.0];
        let spin_q = [-c0 * k.kappa_gamma / r, c0 / r, 0.0];
        let spin_v = [0.0, 0.0, c0 / v];
        // ΔN = −k_n b c0 (φ − σ y)
        let dn_q = [k.k_n * b * c0 * k.sigma, -k.k_n * b * c0, 0.0];
        // static spin forces per wheel (magnitudes; sign s on the wheel)
        let fy0 = f23 * s0 / r;
        let mz0 = f33 * s0 / r;
        // their growth with the load: f23 ∝ N, f33 ∝ N^{4/3}
        let (p23, p33) = (1.0, 4.0 / 3.0);
        let fz0 = k.n0 * c0 + fy0 * s0;
        let t0 = s0 * (f23 * c0 / r - k.n0);
        let mut q = [[0.0; 3]; 3];
        let mut w = [[0.0; 3]; 3];
        for j in 0..3 {
            // both wheels: ΣFy and ΣMz (the load-transfer terms from ΔN)
            let sfy_q =
                2.0 * (-f22 * xi_y_q[j] - f23 * spin_q[j]) + 2.0 * p23 * fy0 * dn_q[j] / k.n0;
            let sfy_v = 2.0 * (-f22 * xi_y_v[j] - f23 * spin_v[j]);
            let smz_q =
                2.0 * (f23 * xi_y_q[j] - f33 * spin_q[j]) + 2.0 * p33 * mz0 * dn_q[j] / k.n0;
            let smz_v = 2.0 * (f23 * xi_y_v[j] - f33 * spin_v[j]);
            // lateral
            q[0][j] += c0 * sfy_q - 2.0 * s0 * dn_q[j];
            w[0][j] += c0 * sfy_v;
            // roll
            q[1][j] += h_t * sfy_q + 2.0 * h_n * dn_q[j];
            w[1][j] += h_t * sfy_v;
            // yaw (spin moments)
            q[2][j] += c0 * smz_q;
            w[2][j] += c0 * smz_v;
        }
        // longitudinal creep: yaw −b ΣsFx = −2 f11 b (λe y/r + b ψ̇/V)
        q[2][0] += -2.0 * f11 * b * k.lambda_e / r;
        w[2][2] += -2.0 * f11 * b * b / v;
        // gravitational terms of the static forces (contact angle and contact points moving)
        q[0][0] += -2.0 * k.kappa_gamma * fz0;
        q[1][0] +=
            2.0 * (fz0 * (k.eta - 1.0 - r * k.kappa_gamma) + t0 * (b * k.kappa_gamma + k.lambda_e));
        q[1][1] += -2.0 * b * t0;
        q[2][0] += -2.0 * f33 * s0 * s0 * k.kappa_gamma / r;
        // gyroscopic moments of the axle spinning at Ω
        w[1][2] += IWY * omega;
        w[2][1] += -IWY * omega;
        // Q = q·x + w·ẋ  →  K3 = −q, C3 = −w
        let neg = |m: [[f64; 3]; 3]| m.map(|row| row.map(|x| -x));
        (neg(q), neg(w))
    }

    /// M, C(V), K(V) of the whole vehicle.
    fn matrices(&self, v: f64) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let m = self.mass();
        let (mut k, mut c) = self.suspension();
        let (k3, c3) = self.contact_matrices(v);
        for &ws in &self.wheelsets {
            let idx: Vec<usize> = WHEELSET_FREE
                .iter()
                .map(|&cd| self.dof(ws, cd).unwrap())
                .collect();
            for a in 0..3 {
                for b in 0..3 {
                    k[(idx[a], idx[b])] += k3[a][b];
                    c[(idx[a], idx[b])] += c3[a][b];
                }
            }
        }
        if self.geometric {
            self.add_geometric_stiffness(&mut k);
        }
        (m, c, k)
    }

    /// The geometric stiffness of the static spring loads. Turned by the exact rotation
    /// R = Rz(ψ) Ry(θ) Rx(φ), a point r of a body rises by −r_z φ²/2 in roll and −r_z θ²/2 in
    /// pitch (second order; no cross term at the centred rest), so a static vertical force
    /// F_z on the body at r adds F_z r_z to its roll and its pitch stiffness. Static loads
    /// (fore–aft symmetry): each secondary spring carries W_c/4 (up on the car body at
    /// r_z = h2 − h_c, down on the frame at h2 − h_f); each primary spring (W_c/2 + W_f)/4
    /// up on the frame at r0 − h_f; the wheelsets' primary points lie on the axle (r_z = 0).
    fn add_geometric_stiffness(&self, k: &mut DMatrix<f64>) {
        let (w_c, w_f) = (M_C * G, M_F * G);
        let mut add = |body: usize, kg: f64| {
            for coord in [ROLL, PITCH] {
                if let Some(i) = self.dof(body, coord) {
                    k[(i, i)] += kg;
                }
            }
        };
        add(0, 4.0 * (w_c / 4.0) * (H2 - H_C));
        for frame in [1, 4] {
            let secondary = 2.0 * (-w_c / 4.0) * (H2 - H_F);
            let primary = 4.0 * ((w_c / 2.0 + w_f) / 4.0) * (R0 - H_F);
            add(frame, secondary + primary);
        }
    }

    /// The first-order state matrix [[0, I], [−M⁻¹K, −M⁻¹C]] (Meirovitch, Fundamentals of
    /// Vibrations, §7.14, state-space form).
    fn state_matrix(&self, v: f64) -> DMatrix<f64> {
        let (m, c, k) = self.matrices(v);
        let n = self.n();
        let minv = m.try_inverse().expect("M is diagonal and positive");
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * k));
        a.view_mut((n, n), (n, n)).copy_from(&(-&minv * c));
        a
    }
}

/// One oscillatory mode: eigenvalue and its shape over the coordinates q.
#[derive(Debug, Clone)]
struct HandMode {
    lambda: Complex<f64>,
    shape: Vec<Complex<f64>>,
}

impl HandMode {
    fn frequency_hz(&self) -> f64 {
        self.lambda.im / (2.0 * PI)
    }
    fn damping_ratio(&self) -> f64 {
        -self.lambda.re / self.lambda.norm()
    }
}

/// Oscillatory modes (Im λ > 0) of a state matrix, with shapes by inverse iteration on
/// (A − λI) (Golub & Van Loan, Matrix Computations, §7.6.1).
fn hand_modes(a: &DMatrix<f64>, n: usize) -> Vec<HandMode> {
    let ac = a.map(|x| Complex::new(x, 0.0));
    let mut out: Vec<HandMode> = a
        .clone()
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im > 1e-6 * l.norm().max(1.0))
        .map(|&l| {
            let shift = l * Complex::new(1.0 + 1e-10, 1e-10);
            let mut s = ac.clone();
            for i in 0..2 * n {
                s[(i, i)] -= shift;
            }
            let lu = s.lu();
            let mut x = nalgebra::DVector::from_element(2 * n, Complex::new(1.0, 0.3));
            for _ in 0..3 {
                x = lu.solve(&x).expect("shifted matrix is regular");
                let norm = x.norm();
                x /= Complex::new(norm, 0.0);
            }
            HandMode {
                lambda: l,
                shape: x.rows(0, n).iter().copied().collect(),
            }
        })
        .collect();
    out.sort_by(|p, q| p.lambda.im.total_cmp(&q.lambda.im));
    out
}

/// Modal assurance criterion |aᴴb|² / (|a|² |b|²) (Allemang & Brown 1982).
fn mac(a: &[Complex<f64>], b: &[Complex<f64>]) -> f64 {
    let ab: Complex<f64> = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let aa: f64 = a.iter().map(Complex::norm_sqr).sum();
    let bb: f64 = b.iter().map(Complex::norm_sqr).sum();
    ab.norm_sqr() / (aa * bb)
}

/// The least damping ratio of the oscillatory modes above 0.1 Hz (the engine's default floor
/// for hunting candidates, `engine stability --min-frequency`).
fn least_damping(veh: &Vehicle, v: f64) -> f64 {
    hand_modes_eigen_only(&veh.state_matrix(v))
        .into_iter()
        .filter(|l| l.im / (2.0 * PI) >= 0.1)
        .map(|l| -l.re / l.norm())
        .fold(f64::INFINITY, f64::min)
}

fn hand_modes_eigen_only(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
    a.clone()
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|l| l.im > 0.0)
        .collect()
}

/// The hand model's linear critical speed [m/s]: the first speed on a grid where the least
/// damping ratio is negative, refined by bisection to 0.01 m/s.
fn hand_critical_speed(veh: &Vehicle) -> Option<f64> {
    let grid: Vec<f64> = (1..=60).map(|k| 5.0 * k as f64).collect();
    let mut lo = grid[0];
    if least_damping(veh, lo) < 0.0 {
        return None;
    }
    for &v in &grid[1..] {
        if least_damping(veh, v) < 0.0 {
            let mut hi = v;
            while hi - lo > 0.01 {
                let mid = 0.5 * (lo + hi);
                if least_damping(veh, mid) < 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        lo = v;
    }
    None
}

/// The model file as the engine reads it, with the given kinematics.
fn engine_spec(kinematics: Kinematics) -> engine::spec::Spec {
    let mut spec = engine::load::load_model(&repo_path("models/examples/corail_cone.yaml"))
        .unwrap_or_else(|e| panic!("{}", e.render()));
    spec.kinematics = kinematics;
    spec
}

/// The engine's linearisation of corail_cone.yaml at `v` [m/s], through the library.
fn engine_modes(
    v: f64,
    kinematics: Kinematics,
) -> (Vec<String>, Vec<engine::analysis::modes::Mode>) {
    let spec = engine_spec(kinematics);
    let model = engine::compile::compile(&spec_at_speed(&spec, v))
        .unwrap_or_else(|e| panic!("{}", e.render()));
    let ideal = model.on_ideal_track();
    let lin =
        linearise(ideal.as_ref().unwrap_or(&model)).unwrap_or_else(|e| panic!("{}", e.render()));
    let modes = modes_of(&lin).unwrap_or_else(|e| panic!("{}", e.render()));
    (lin.names.clone(), modes)
}

#[test]
fn corail_cone_modes_and_critical_speed_match_an_independent_linear_model() {
    let contact = centred_contact().unwrap();
    println!("centred contact: {contact:?}");
    let mut failures = Vec::new();
    // the engine's first-order rotations against the hand model as written, and its exact
    // rotations against the hand model with the geometric stiffness of the static loads
    for (kinematics, geometric) in [(Kinematics::Linear, false), (Kinematics::Exact, true)] {
        let mut veh = Vehicle::new(contact);
        veh.geometric = geometric;
        println!("\n==== engine {kinematics:?} kinematics; hand geometric stiffness: {geometric}");
        for kmh in [114.0, 200.0] {
            let v = kmh / 3.6;
            let hand = hand_modes(&veh.state_matrix(v), veh.n());
            let (names, eng) = engine_modes(v, kinematics);
            // the engine's coordinates in the hand model's order
            let perm: Vec<usize> = veh
                .names
                .iter()
                .map(|nm| {
                    names
                        .iter()
                        .position(|e| e == nm)
                        .unwrap_or_else(|| panic!("no engine coordinate {nm} in {names:?}"))
                })
                .collect();
            let eng_osc: Vec<_> = eng.iter().filter(|m| m.is_oscillatory()).collect();
            println!(
                "\n{kmh} km/h: hand model {} oscillatory modes, engine {} ({} modes in all)",
                hand.len(),
                eng_osc.len(),
                eng.len()
            );
            println!(
                "{:>3} {:>9} {:>8} {:>9} {:>8} {:>8} {:>8} {:>5}  dominant (engine)",
                "#", "f hand", "ζ hand", "f engine", "ζ engine", "Δf [%]", "Δζ", "MAC"
            );
            // The two bogies give pairs of modes at (nearly) the same frequency, whose shapes are
            // any combination within the pair: each engine mode is matched once, the unused one
            // of the largest MAC.
            let mut used = vec![false; eng_osc.len()];
            for (i, h) in hand.iter().enumerate() {
                let fh = h.frequency_hz();
                let best = eng_osc
                    .iter()
                    .enumerate()
                    .filter(|&(j, e)| !used[j] && (e.damped_frequency_hz - fh).abs() < 0.2 * fh)
                    .map(|(j, e)| {
                        let shape: Vec<Complex<f64>> = perm
                            .iter()
                            .map(|&p| Complex::new(e.shape[p].re, e.shape[p].im))
                            .collect();
                        (j, mac(&h.shape, &shape))
                    })
                    .max_by(|p, q| p.1.total_cmp(&q.1));
                let Some((j, m)) = best else {
                    failures.push(format!(
                        "{kmh} km/h: hand mode {fh:.3} Hz has no engine mode"
                    ));
                    continue;
                };
                let e = eng_osc[j];
                used[j] = true;
                let df = (e.damped_frequency_hz - fh) / fh;
                let dz = e.damping_ratio - h.damping_ratio();
                let dom: Vec<String> = e.dominant(0.5).map(|p| p.name.clone()).take(3).collect();
                println!(
                    "{:>3} {:>9.4} {:>8.4} {:>9.4} {:>8.4} {:>8.3} {:>8.4} {:>5.2}  {}",
                    i + 1,
                    fh,
                    h.damping_ratio(),
                    e.damped_frequency_hz,
                    e.damping_ratio,
                    100.0 * df,
                    dz,
                    m,
                    dom.join(", ")
                );
                if df.abs() > 0.01 || dz.abs() > 0.01 {
                    failures.push(format!(
                        "{kmh} km/h: mode {fh:.4} Hz ζ {:.4} vs engine {:.4} Hz ζ {:.4}",
                        h.damping_ratio(),
                        e.damped_frequency_hz,
                        e.damping_ratio
                    ));
                }
            }
        }
        // linear critical speeds
        let v_hand = hand_critical_speed(&veh).expect("the hand model has a critical speed");
        let spec = engine_spec(kinematics);
        let speeds: Vec<f64> = (1..=12).map(|k| 50.0 * k as f64 / 3.6).collect();
        let sweep = speed_scan(
            &spec,
            &speeds,
            &engine::analysis::modes::ScanOptions::default(),
        )
        .unwrap_or_else(|e| panic!("{}", e.render()));
        let crit = sweep.critical.expect("the engine finds a critical speed");
        let v_eng = crit.point.speed;
        println!(
            "\nlinear critical speed: hand {:.2} km/h, engine {:.2} km/h at {:.3} Hz ({}), {:+.3} %",
            v_hand * 3.6,
            v_eng * 3.6,
            crit.point.frequency_hz,
            crit.dominant.join(", "),
            100.0 * (v_eng - v_hand) / v_hand
        );
        if ((v_eng - v_hand) / v_hand).abs() > 0.01 {
            failures.push(format!(
                "{kinematics:?}: critical speed: hand {:.2} km/h, engine {:.2} km/h",
                v_hand * 3.6,
                v_eng * 3.6
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
