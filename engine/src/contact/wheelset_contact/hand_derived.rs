//! The wheelset contact with hand-derived partials, for the configurations most models use:
//! profile-based Hertz contact (no precomputed mechanics table), no normal damping, and
//! Kalker's linear law with or without Johnson–Vermeulen or Shen–Hedrick–Elkins saturation.
//!
//! The formulas are [`WheelsetContactFn::outputs`]'s (a test checks values and partials
//! against it); the partials follow the structure forward-mode differentiation cannot see:
//! - everything read from the contact table, Hertz's shape and Kalker's coefficients depends
//!   on the lateral displacement y only, so carries one derivative (d/dy);
//! - the normal loads depend on y, the roll and the load (track-following) or y, z and the
//!   roll (elastic), so carry three;
//! - only the creepages, the creep forces and the forces on the wheelset carry a full row.
//!
//! Hertz's ellipse is scaled from the approach u that gives the load, α = √(u/(r_δ (A+B)))
//! (δ = r_δ α² (A+B), Johnson 1985 eq. 4.37), the same α as (c N)^{1/3} for N = K_H u^{3/2}
//! without a cube root.

use num_dual::{Dual64, DualNum};

use super::{
    B_MIN, NIN, Q_SMALL, QuasiStaticNormalFn, WHEEL_QUANTITIES, WheelsetContactFn, input, output,
    pow15,
};
use crate::contact::creep_force::CreepLaw;
use crate::contact::element::{PACKED, packed_wheel};
use crate::contact::hertz::HertzTable;
use crate::contact::kalker::KalkerCoefficients;

/// The partials of a contact quantity in the contact's intermediates: the normal load N, the
/// creepages ξx, ξy, φ, and directly (at fixed load and creepages) the lateral displacement
/// y and the roll. [`Chain::expand`] turns them into partials in the inputs.
#[derive(Debug, Clone, Copy, Default)]
struct Sens {
    n: f64,
    xi_x: f64,
    xi_y: f64,
    spin: f64,
    y: f64,
    roll: f64,
}

impl Sens {
    /// Direct partials in y alone.
    fn in_y(y: f64) -> Self {
        Self {
            y,
            ..Self::default()
        }
    }

    /// `a s + b t`.
    #[inline]
    fn lin(a: f64, s: &Self, b: f64, t: &Self) -> Self {
        Self {
            n: a * s.n + b * t.n,
            xi_x: a * s.xi_x + b * t.xi_x,
            xi_y: a * s.xi_y + b * t.xi_y,
            spin: a * s.spin + b * t.spin,
            y: a * s.y + b * t.y,
            roll: a * s.roll + b * t.roll,
        }
    }

    /// `a s`.
    #[inline]
    fn scale(a: f64, s: &Self) -> Self {
        Self::lin(a, s, 0.0, &Self::default())
    }

    /// From a creep law's partials in (N, y at fixed N, ξx, ξy, φ), of creepages scaled by `k`.
    #[inline]
    fn of_law(p: &[f64; 5], k: f64) -> Self {
        Self {
            n: p[0],
            y: p[1],
            xi_x: k * p[2],
            xi_y: k * p[3],
            spin: k * p[4],
            roll: 0.0,
        }
    }
}

/// The partials of a contact's intermediates in the inputs, each in the few inputs it
/// depends on.
#[derive(Debug, Clone, Copy, Default)]
struct Chain {
    /// ∂N/∂(y, z, roll, load).
    n: [f64; 4],
    /// ∂ξx/∂(y, ẋ, θ̇, ψ̇).
    xi_x: [f64; 4],
    /// ∂ξy/∂(y, ψ, ẏ, ż, φ̇).
    xi_y: [f64; 5],
    /// ∂φ/∂(y, roll, θ̇, ψ̇).
    spin: [f64; 4],
}

impl Chain {
    /// The partials in the inputs of a quantity whose partials in the intermediates are `s`.
    #[inline]
    fn expand(&self, s: &Sens) -> [f64; NIN] {
        let (n, x, y, p) = (&self.n, &self.xi_x, &self.xi_y, &self.spin);
        let mut r = [0.0; NIN];
        r[input::Y] = s.n * n[0] + s.xi_x * x[0] + s.xi_y * y[0] + s.spin * p[0] + s.y;
        r[input::Z] = s.n * n[1];
        r[input::ROLL] = s.n * n[2] + s.spin * p[1] + s.roll;
        r[input::YAW] = s.xi_y * y[1];
        r[input::Y_DOT] = s.xi_y * y[2];
        r[input::Z_DOT] = s.xi_y * y[3];
        r[input::ROLL_DOT] = s.xi_y * y[4];
        r[input::X_DOT] = s.xi_x * x[1];
        r[input::PITCH_DOT] = s.xi_x * x[2] + s.spin * p[2];
        r[input::YAW_DOT] = s.xi_x * x[3] + s.spin * p[3];
        r[input::LOAD] = s.n * n[3];
        r
    }
}

/// The partials in the inputs of a sum over both contacts, of quantities whose partials in
/// their contact's intermediates are `s[0]`, `s[1]`.
#[inline]
fn expand_both(chain: &[Chain; 2], s: [&Sens; 2]) -> [f64; NIN] {
    let [a, b] = [chain[0].expand(s[0]), chain[1].expand(s[1])];
    std::array::from_fn(|m| a[m] + b[m])
}

/// Taylor coefficients (−1)^k/(2k+1)! of sin x / x and (−1)^k/(2k)! of cos x in x², k ≤ 10.
const SIN_COS_TAYLOR: ([f64; 11], [f64; 11]) = {
    let (mut s, mut c) = ([0.0; 11], [0.0; 11]);
    let mut f = 1.0; // n!
    let mut n = 0;
    while n < 22 {
        let sign = if (n / 2) % 2 == 0 { 1.0 } else { -1.0 };
        if n % 2 == 0 {
            c[n / 2] = sign / f;
        } else {
            s[n / 2] = sign / f;
        }
        n += 1;
        f *= n as f64;
    }
    (s, c)
};

/// The widest contact angle [rad] for [`sin_cos_angle`]'s polynomials (72°, beyond the
/// flange angles of common profiles).
const SIN_COS_RANGE: f64 = 1.25;

/// sin and cos of a contact angle: for |γ| ≤ 1.25 rad their Taylor polynomials in γ² to
/// degree 21 and 20 (the next terms are below 1e-18 there), to a few ulps of the library's
/// (a test checks), about a fifth of its instructions; other angles go to `f64::sin_cos`.
#[inline]
fn sin_cos_angle(x: f64) -> (f64, f64) {
    if !(x.abs() <= SIN_COS_RANGE) {
        return x.sin_cos();
    }
    let (ks, kc) = &SIN_COS_TAYLOR;
    let x2 = x * x;
    let (mut s, mut c) = (ks[10], kc[10]);
    for k in (0..10).rev() {
        s = s * x2 + ks[k];
        c = c * x2 + kc[k];
    }
    (x * s, c)
}

#[cfg(test)]
#[test]
fn contact_angle_sine_and_cosine_match_the_library() {
    for i in -2600..=2600 {
        let x = f64::from(i) * 5e-4 + 1e-7;
        let (s, c) = sin_cos_angle(x);
        let (s0, c0) = x.sin_cos();
        assert!(
            (s - s0).abs() <= 3.0 * f64::EPSILON * s0.abs().max(1e-300),
            "sin {x}: {s} vs {s0}"
        );
        assert!(
            (c - c0).abs() <= 3.0 * f64::EPSILON * c0.abs(),
            "cos {x}: {c} vs {c0}"
        );
    }
    assert_eq!(sin_cos_angle(2.0), 2.0f64.sin_cos());
    assert!(sin_cos_angle(f64::NAN).0.is_nan());
}

/// The creep laws the hand-derived kernel covers.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Law {
    Linear,
    JohnsonVermeulen,
    ShenHedrickElkins,
}

/// One wheel's geometry and Hertz shape, each with its derivative in y (`d_…`).
#[derive(Debug, Clone, Copy, Default)]
struct Wheel {
    r: f64,
    d_r: f64,
    gamma: f64,
    d_gamma: f64,
    yc: f64,
    d_yc: f64,
    l: f64,
    d_l: f64,
    sg: f64,
    d_sg: f64,
    cg: f64,
    d_cg: f64,
    /// Hertz constant K_H, ellipse factors m_x, m_y, c (a = m_x (c N)^{1/3}) and
    /// h = 1/(r_δ (A+B)) (α² = h u).
    k: f64,
    d_k: f64,
    mx: f64,
    d_mx: f64,
    my: f64,
    d_my: f64,
    cc: f64,
    d_cc: f64,
    h: f64,
    /// Kalker's C11, C22, C23, C33 at m_x/m_y.
    kc: [f64; 4],
    d_kc: [f64; 4],
}

impl WheelsetContactFn {
    fn hand_law(&self) -> Option<Law> {
        match self.mechanics.law() {
            CreepLaw::KalkerLinear => Some(Law::Linear),
            CreepLaw::JohnsonVermeulen => Some(Law::JohnsonVermeulen),
            CreepLaw::ShenHedrickElkins => Some(Law::ShenHedrickElkins),
            CreepLaw::Fastsim(_) | CreepLaw::Polach(_) => None,
        }
    }

    /// Whether [`Self::hand_derived`] covers this configuration.
    pub(super) fn has_hand_derived(&self) -> bool {
        self.columns.tabulated.is_none() && self.normal_damping == 0.0 && self.hand_law().is_some()
    }

    fn wheel<const JAC: bool>(&self, i: usize, cols: &[(f64, f64); PACKED], y_r: f64) -> Wheel {
        let b = packed_wheel(i);
        let [
            (r, d_r),
            (gamma, d_gamma),
            (yc, d_yc),
            (ra, d_ra),
            (rb, d_rb),
        ] = std::array::from_fn(|k| cols[b + k]);
        let (sg, cg) = sin_cos_angle(gamma);
        let (a_curv, d_a) = (ra * 0.5, d_ra * 0.5);
        let (b_curv, d_b) = if rb * 0.5 > B_MIN {
            (rb * 0.5, d_rb * 0.5)
        } else {
            (B_MIN, 0.0)
        };
        let mut w = Wheel {
            r,
            d_r,
            gamma,
            d_gamma,
            yc,
            d_yc,
            l: yc - y_r,
            d_l: d_yc - 1.0,
            sg,
            d_sg: cg * d_gamma,
            cg,
            d_cg: -sg * d_gamma,
            ..Wheel::default()
        };
        // Hertz's shape and Kalker's coefficients, with their y-derivatives
        let shape: [(f64, f64); 9] = if JAC {
            match self.contact_shape(Dual64::new(a_curv, d_a), Dual64::new(b_curv, d_b)) {
                Some(v) => v.map(|d| (d.re, d.eps)),
                None => return w.outside_hertz(),
            }
        } else {
            match self.contact_shape(a_curv, b_curv) {
                Some(v) => v.map(|v| (v, 0.0)),
                None => return w.outside_hertz(),
            }
        };
        let [k, mx, my, cc, h, c11, c22, c23, c33] = shape;
        (w.k, w.d_k, w.mx, w.d_mx, w.my, w.d_my) = (k.0, k.1, mx.0, mx.1, my.0, my.1);
        (w.cc, w.d_cc, w.h) = (cc.0, cc.1, h.0);
        w.kc = [c11.0, c22.0, c23.0, c33.0];
        w.d_kc = [c11.1, c22.1, c23.1, c33.1];
        w
    }

    /// At the relative curvatures A, B: Hertz's constant K_H, ellipse factors m_x, m_y, c,
    /// h = 1/(r_δ (A+B)), and Kalker's C11, C22, C23, C33 at the ellipse's a/b = m_x/m_y;
    /// `None` outside Hertz theory.
    fn contact_shape<D: DualNum<Primitive = f64> + Copy>(&self, a: D, b: D) -> Option<[D; 9]> {
        let s = HertzTable::global().shape(a, b).ok()?;
        let (mx, my, cc) = s.ellipse_factors(&self.material);
        let k = s.hertz_constant(&self.material);
        let h = (s.r_delta * s.curvature_sum).recip();
        let kc = self.mechanics.kalker().coefficients(mx, my);
        Some([k, mx, my, cc, h, kc.c11, kc.c22, kc.c23, kc.c33])
    }

    /// The outputs, and with `JAC` their partials row-major `NOUT × NIN` in `jac`, in every
    /// input (varying or not): those of the generalised forces, and with `channel_rows` those
    /// of every other output (else left as they were).
    ///
    /// The partials go through the contact's intermediates: each quantity's partials in the
    /// load, the creepages, y and the roll ([`Sens`]), expanded by the intermediates' own
    /// partials in the inputs ([`Chain`]).
    pub(super) fn hand_derived<const JAC: bool>(
        &self,
        x: &[f64; NIN],
        out: &mut [f64],
        jac: &mut [f64],
        channel_rows: bool,
    ) {
        let law = self.hand_law().unwrap_or(Law::Linear);
        let [
            y_r,
            z_r,
            phi_r,
            psi,
            ydot,
            zdot,
            phidot,
            xdot,
            thetadot,
            psidot,
            load,
        ] = *x;
        let c = &self.columns;
        let at = c.roll.segment(y_r);
        let packed = c.packed_at::<JAC>(at);
        let [(roll_tab, d_roll), (z_tab, d_ztab)] = [packed[0], packed[1]];
        let dphi = phi_r - roll_tab;
        let dz = z_tab - z_r;
        let w = [
            self.wheel::<JAC>(0, &packed, y_r),
            self.wheel::<JAC>(1, &packed, y_r),
        ];

        // normal loads, the approaches that give them, and their partials in (y, z, roll, Q)
        let mut approach = [0.0; 2];
        let mut g_approach = [[0.0; 3]; 2]; // ∂/∂(y, z, roll)
        for i in 0..2 {
            let wi = &w[i];
            approach[i] = (dz - dphi * wi.l) * wi.cg;
            g_approach[i] = [
                wi.cg * (d_ztab + wi.l * d_roll - dphi * wi.d_l) + (dz - dphi * wi.l) * wi.d_cg,
                -wi.cg,
                -wi.cg * wi.l,
            ];
        }
        let mut normal = [0.0; 2];
        let mut u = [0.0; 2];
        let mut chain = [Chain::default(); 2];
        if self.elastic {
            for i in 0..2 {
                let v = approach[i];
                if v > 0.0 {
                    u[i] = v;
                    normal[i] = w[i].k * pow15(v);
                    if JAC {
                        let s = 1.5 * w[i].k * v.sqrt();
                        let g = &g_approach[i];
                        chain[i].n = [s * g[0] + pow15(v) * w[i].d_k, s * g[1], s * g[2], 0.0];
                    }
                }
            }
        } else {
            // Σ N_i cos γ_i = load with offsets Δ_i = −(φ_r − φ_tab) l_i cos γ_i
            let d = [0, 1].map(|i| -(dphi * w[i].l * w[i].cg));
            let qs = [load, d[0], d[1], w[0].k, w[1].k, w[0].cg, w[1].cg];
            let mut j = [0.0; 14];
            (normal, u) = QuasiStaticNormalFn::evaluate(&qs, JAC.then_some(&mut j[..]));
            if JAC {
                // ∂Δ_i/∂y and ∂Δ_i/∂roll
                let dd = [0, 1].map(|i| {
                    let wi = &w[i];
                    (
                        wi.l * wi.cg * d_roll - dphi * (wi.d_l * wi.cg + wi.l * wi.d_cg),
                        -wi.l * wi.cg,
                    )
                });
                for i in 0..2 {
                    let j = &j[i * 7..i * 7 + 7];
                    chain[i].n = [
                        j[1] * dd[0].0
                            + j[2] * dd[1].0
                            + j[3] * w[0].d_k
                            + j[4] * w[1].d_k
                            + j[5] * w[0].d_cg
                            + j[6] * w[1].d_cg,
                        0.0,
                        j[1] * dd[0].1 + j[2] * dd[1].1,
                        j[0],
                    ];
                }
            }
        }

        // creepages, creep forces and the forces on the wheelset
        let (v, om) = (self.speed, self.spin);
        let inv_v = 1.0 / v;
        let omega_x = phidot - psi * om;
        let omega_y = thetadot + om;
        let omega_z = psidot + phi_r * om;
        let ks = self.creep_scale;
        let g_shear = self.mechanics.material().shear;
        let mut force = [0.0; 6];
        // the generalised forces' partials in each contact's intermediates
        let mut s_force = [[Sens::default(); 6]; 2];
        let mut fy_sum = 0.0;
        for i in 0..2 {
            let wi = &w[i];
            let ch = &mut chain[i];
            let si = if i == 0 { 1.0 } else { -1.0 };
            let (r, l, sg, cg) = (wi.r, wi.l, wi.sg, wi.cg);
            let n = normal[i];
            let vx = xdot + v - omega_y * r - psidot * l;
            let vy = ydot + omega_x * r;
            let vz = zdot + phidot * l;
            let xi_x = vx * inv_v;
            let xi_y = (vy * cg + vz * sg * si) * inv_v;
            let spin = (omega_y * sg * (-si) + omega_z * cg) * inv_v;
            if JAC {
                ch.xi_x = [
                    -(omega_y * wi.d_r + psidot * wi.d_l) * inv_v,
                    inv_v,
                    -r * inv_v,
                    -l * inv_v,
                ];
                ch.xi_y = [
                    (omega_x * wi.d_r * cg
                        + vy * wi.d_cg
                        + si * (phidot * wi.d_l * sg + vz * wi.d_sg))
                        * inv_v,
                    -om * r * cg * inv_v,
                    cg * inv_v,
                    sg * si * inv_v,
                    (r * cg + l * sg * si) * inv_v,
                ];
                ch.spin = [
                    (-si * omega_y * wi.d_sg + omega_z * wi.d_cg) * inv_v,
                    om * cg * inv_v,
                    -si * sg * inv_v,
                    cg * inv_v,
                ];
            }
            let ch = &chain[i];

            // the ellipse and the creep law
            let (mut fx, mut fy, mut mz, mut semi_a, mut semi_b) = (0.0, 0.0, 0.0, 0.0, 0.0);
            let (mut s_fx, mut s_fy, mut s_mz) =
                (Sens::default(), Sens::default(), Sens::default());
            let (mut s_a, mut s_b) = (Sens::default(), Sens::default());
            if n > 0.0 {
                let alpha = (u[i] * wi.h).sqrt();
                // α's partials in N and in y at fixed N, as for α = (c N)^{1/3}
                let alpha_n = alpha / (3.0 * n);
                let alpha_y = alpha * wi.d_cc / (3.0 * wi.cc);
                semi_a = wi.mx * alpha;
                semi_b = wi.my * alpha;
                if JAC && channel_rows {
                    s_a.n = wi.mx * alpha_n;
                    s_a.y = wi.mx * alpha_y + wi.d_mx * alpha;
                    s_b.n = wi.my * alpha_n;
                    s_b.y = wi.my * alpha_y + wi.d_my * alpha;
                }
                let limit = self.friction * n;
                let saturates = law != Law::Linear;
                if self.creep_forces && semi_a > 0.0 && semi_b > 0.0 && !(saturates && limit <= 0.0)
                {
                    let c2 = semi_a * semi_b;
                    let ellipse = Ellipse {
                        a: semi_a,
                        b: semi_b,
                        c2_n: 2.0 * c2 * alpha_n / alpha,
                        c2_y: alpha * alpha * (wi.d_mx * wi.my + wi.mx * wi.d_my)
                            + 2.0 * c2 * alpha_y / alpha,
                        kc: wi.kc,
                        d_kc: wi.d_kc,
                        shear: g_shear,
                    };
                    let (f, p) = creep_law::<JAC>(
                        law,
                        &ellipse,
                        [xi_x * ks, xi_y * ks, spin * ks],
                        n,
                        limit,
                    );
                    (fx, fy, mz) = (f[0], f[1], f[2]);
                    if JAC {
                        (s_fx, s_fy, s_mz) = (
                            Sens::of_law(&p[0], ks),
                            Sens::of_law(&p[1], ks),
                            Sens::of_law(&p[2], ks),
                        );
                    }
                }
            }

            // force of the rail on the wheel in the track frame: Fx x̂ + Fy t + N n
            let fy_t = fy * cg - n * sg * si;
            let fz_t = fy * sg * si + n * cg;
            // at the contact point (0, l, −(r − φ_r l)) from the wheelset centre, with the spin
            // moment Mz n about the normal n = (0, −s sin γ, cos γ)
            let arm_z = -(r - phi_r * l);
            force[0] += fx;
            force[1] += fy_t;
            force[2] += fz_t;
            force[3] += l * fz_t - arm_z * fy_t;
            force[4] += arm_z * fx - mz * sg * si;
            force[5] += mz * cg - l * fx;
            fy_sum += fy_t;
            let y_force = -fy_t * si;
            let q_force = fz_t;
            let q_clamped = if q_force > Q_SMALL { q_force } else { Q_SMALL };
            let yq = y_force / q_clamped;
            let base = output::WHEEL + i * WHEEL_QUANTITIES.len();
            out[base..base + WHEEL_QUANTITIES.len()].copy_from_slice(&[
                n,
                fx,
                fy,
                mz,
                xi_x,
                xi_y,
                spin,
                y_force,
                q_force,
                yq,
                r,
                wi.gamma,
                wi.yc,
                semi_a,
                semi_b,
                approach[i],
            ]);
            if !JAC {
                continue;
            }
            let s_n = Sens {
                n: 1.0,
                ..Sens::default()
            };
            let mut s_fy_t = Sens::lin(cg, &s_fy, -sg * si, &s_n);
            s_fy_t.y += fy * wi.d_cg - n * wi.d_sg * si;
            let mut s_fz_t = Sens::lin(sg * si, &s_fy, cg, &s_n);
            s_fz_t.y += fy * wi.d_sg * si + n * wi.d_cg;
            // the arm's partial in y (in the roll: l)
            let arm_y = -(wi.d_r - phi_r * wi.d_l);
            let mut s_mx = Sens::lin(l, &s_fz_t, -arm_z, &s_fy_t);
            s_mx.y += fz_t * wi.d_l - fy_t * arm_y;
            s_mx.roll -= fy_t * l;
            let mut s_my = Sens::lin(arm_z, &s_fx, -sg * si, &s_mz);
            s_my.y += fx * arm_y - mz * wi.d_sg * si;
            s_my.roll += fx * l;
            let mut s_mz_w = Sens::lin(cg, &s_mz, -l, &s_fx);
            s_mz_w.y += mz * wi.d_cg - fx * wi.d_l;
            s_force[i] = [s_fx, s_fy_t, s_fz_t, s_mx, s_my, s_mz_w];
            if !channel_rows {
                continue;
            }
            let s_y_force = Sens::scale(-si, &s_fy_t);
            let s_yq = if q_force > Q_SMALL {
                Sens::lin(1.0 / q_clamped, &s_y_force, -yq / q_clamped, &s_fz_t)
            } else {
                Sens::scale(1.0 / Q_SMALL, &s_y_force)
            };
            let unit = |set: fn(&mut Sens)| {
                let mut s = Sens::default();
                set(&mut s);
                s
            };
            let rows = [
                s_n,
                s_fx,
                s_fy,
                s_mz,
                unit(|s| s.xi_x = 1.0),
                unit(|s| s.xi_y = 1.0),
                unit(|s| s.spin = 1.0),
                s_y_force,
                s_fz_t,
                s_yq,
                Sens::in_y(wi.d_r),
                Sens::in_y(wi.d_gamma),
                Sens::in_y(wi.d_yc),
                s_a,
                s_b,
            ];
            for (q, s) in rows.iter().enumerate() {
                jac[(base + q) * NIN..(base + q + 1) * NIN].copy_from_slice(&ch.expand(s));
            }
            // the approach, before the load
            let mut g = [0.0; NIN];
            (g[input::Y], g[input::Z], g[input::ROLL]) =
                (g_approach[i][0], g_approach[i][1], g_approach[i][2]);
            let q = base + rows.len();
            jac[q * NIN..(q + 1) * NIN].copy_from_slice(&g);
        }
        out[..6].copy_from_slice(&force);
        out[output::SUM_Y] = -fy_sum;
        out[output::ROLL_TABLE] = roll_tab;
        out[output::Z_TABLE] = z_tab;
        out[output::HERTZ_CONSTANT] = w[0].k;
        out[output::HERTZ_CONSTANT + 1] = w[1].k;
        if JAC {
            for k in 0..6 {
                let row = expand_both(&chain, [&s_force[0][k], &s_force[1][k]]);
                jac[k * NIN..(k + 1) * NIN].copy_from_slice(&row);
            }
        }
        if JAC && channel_rows {
            let k = output::SUM_Y;
            let s_sum = [0, 1].map(|i| Sens::scale(-1.0, &s_force[i][1]));
            let row = expand_both(&chain, [&s_sum[0], &s_sum[1]]);
            jac[k * NIN..(k + 1) * NIN].copy_from_slice(&row);
            // the rows of quantities of y alone
            jac[output::ROLL_TABLE * NIN..].fill(0.0);
            jac[output::ROLL_TABLE * NIN + input::Y] = d_roll;
            jac[output::Z_TABLE * NIN + input::Y] = d_ztab;
            jac[output::HERTZ_CONSTANT * NIN + input::Y] = w[0].d_k;
            jac[(output::HERTZ_CONSTANT + 1) * NIN + input::Y] = w[1].d_k;
        }
    }
}

impl Wheel {
    /// Curvatures outside Hertz theory: no contact shape (NaN, as the general kernel).
    fn outside_hertz(mut self) -> Self {
        let nan = f64::NAN;
        (self.k, self.mx, self.my, self.cc, self.h) = (nan, nan, nan, nan, nan);
        (self.d_k, self.d_mx, self.d_my, self.d_cc) = (nan, nan, nan, nan);
        self.kc = [nan; 4];
        self.d_kc = [nan; 4];
        self
    }
}

/// The contact ellipse as the creep law sees it: its semi-axes, c² = ab's partials in N and in
/// y at fixed N, Kalker's coefficients with their y-derivatives, the shear modulus.
struct Ellipse {
    a: f64,
    b: f64,
    c2_n: f64,
    c2_y: f64,
    kc: [f64; 4],
    d_kc: [f64; 4],
    shear: f64,
}

/// Kalker's linear law (`ContactMechanics::creep_forces_with_coefficients`), optionally
/// saturated at the friction limit μN: [Fx, Fy, Mz] from the (scaled) creepages `xi`, and
/// with `JAC` their partials in (N, y at fixed N, ξx, ξy, φ).
fn creep_law<const JAC: bool>(
    law: Law,
    e: &Ellipse,
    xi: [f64; 3],
    n: f64,
    limit: f64,
) -> ([f64; 3], [[f64; 5]; 3]) {
    let [c11, c22, c23, c33] = e.kc;
    let g = e.shear;
    let f = KalkerCoefficients { c11, c22, c23, c33 }.dimensional(e.a, e.b, g);
    let (f11, f22, f23, f33) = (f.f11, f.f22, f.f23, f.f33);
    let c2 = e.a * e.b;
    let c1 = c2.sqrt();
    let [kx, ky, sp] = xi;
    let spin = law != Law::JohnsonVermeulen;
    let fx0 = -f11 * kx;
    let (fy0, mz0) = if spin {
        (-f22 * ky - f23 * sp, f23 * ky - f33 * sp)
    } else {
        (-f22 * ky, 0.0)
    };
    let (mut px, mut py, mut pm) = ([0.0; 5], [0.0; 5], [0.0; 5]);
    if JAC {
        let [d11, d22, d23, d33] = e.d_kc;
        // (∂/∂N, ∂/∂y) of f_jk = G C_jk c^p for c^p = c², c³, c⁴ (p(c²)^{p/2−1} ∂c²)
        let pf = |cj: f64, dj: f64, pow_c: f64, d_pow_c: f64| {
            [
                g * cj * d_pow_c * e.c2_n,
                g * (cj * d_pow_c * e.c2_y + pow_c * dj),
            ]
        };
        let p11 = pf(c11, d11, c2, 1.0);
        let p22 = pf(c22, d22, c2, 1.0);
        px = [-kx * p11[0], -kx * p11[1], -f11, 0.0, 0.0];
        if spin {
            let p23 = pf(c23, d23, c2 * c1, 1.5 * c1);
            let p33 = pf(c33, d33, c2 * c2, 2.0 * c2);
            py = [
                -ky * p22[0] - sp * p23[0],
                -ky * p22[1] - sp * p23[1],
                0.0,
                -f22,
                -f23,
            ];
            pm = [
                ky * p23[0] - sp * p33[0],
                ky * p23[1] - sp * p33[1],
                0.0,
                f23,
                -f33,
            ];
        } else {
            py = [-ky * p22[0], -ky * p22[1], 0.0, -f22, 0.0];
        }
    }
    if law == Law::Linear {
        return ([fx0, fy0, mz0], [px, py, pm]);
    }
    // the saturation cubic of `creep_force::saturation_ratio`: ε(u), u = F0/(μN)
    let f0_sq = fx0 * fx0 + fy0 * fy0;
    let mut eps = 1.0;
    let mut p_eps = [0.0; 5];
    if f0_sq > 0.0 {
        let f0 = f0_sq.sqrt();
        let u = f0 / limit;
        let d_eps;
        (eps, d_eps) = if u <= 3.0 {
            (1.0 - u / 3.0 + u * u / 27.0, -1.0 / 3.0 + 2.0 * u / 27.0)
        } else {
            (1.0 / u, -1.0 / (u * u))
        };
        if JAC {
            // ∂u = (Fx0 ∂Fx0 + Fy0 ∂Fy0)/(F0 μN) − u ∂N/N
            let w = 1.0 / (f0 * limit);
            p_eps = std::array::from_fn(|v| d_eps * (fx0 * px[v] + fy0 * py[v]) * w);
            p_eps[0] -= d_eps * u / n;
        }
    }
    let sat =
        |f0: f64, p: &[f64; 5]| -> [f64; 5] { std::array::from_fn(|v| eps * p[v] + f0 * p_eps[v]) };
    let partials = if JAC {
        [sat(fx0, &px), sat(fy0, &py), sat(mz0, &pm)]
    } else {
        [[0.0; 5]; 3]
    };
    ([fx0 * eps, fy0 * eps, mz0 * eps], partials)
}
