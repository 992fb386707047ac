//! The wheelset contact with hand-derived partials, for the configurations most models use:
//! profile-based Hertz contact (no precomputed mechanics table), no normal damping, and
//! Kalker's linear law with or without Johnson–Vermeulen or Shen–Hedrick–Elkins saturation.
//!
//! The formulas are [`WheelsetContactFn::outputs`]'s (a test checks values and partials
//! against it); the partials follow the structure forward-mode differentiation cannot see:
//! - everything read from the contact table, Hertz's shape and Kalker's coefficients depends
//!   on the lateral displacement y only, so carries one derivative (d/dy);
//! - every other quantity of a contact carries its partials in the contact's intermediates
//!   — the normal load, the three creepages, and directly y and the roll ([`Sens`]) — and
//!   these intermediates their own few partials in the inputs ([`Chain`]), multiplied out
//!   only for the rows asked for.
//!
//! Both contacts go through the same formulas side by side, in the two lanes of a [`Pair`]
//! (left, right), which the compiler turns into two-wide SIMD arithmetic; only Hertz's shape
//! and Kalker's coefficients (table lookups) and the quasi-static loads (which couple the
//! wheels) are computed wheel by wheel.
//!
//! Hertz's ellipse is scaled from the approach u that gives the load, α = √(u/(r_δ (A+B)))
//! (δ = r_δ α² (A+B), Johnson 1985 eq. 4.37), the same α as (c N)^{1/3} for N = K_H u^{3/2}
//! without a cube root.

mod lanes;

use num_dual::{Dual64, DualNum};

use self::lanes::{Mask, Pair};
use super::adapters::QuasiStaticNormalFn;
use super::function::WheelsetContactFn;
use super::layout::{B_MIN, NIN, Q_SMALL, Rows, WHEEL_QUANTITIES, input, output};
use crate::contact::columns::{PACKED, packed_wheel};
use crate::contact::creep_force::CreepLaw;
use crate::contact::hertz::HertzTable;

const ZERO: Pair = Pair::splat(0.0);

/// The partials of a contact quantity, for both contacts (lanes), in the contact's
/// intermediates: the normal load N, the creepages ξx, ξy, φ, and directly (at fixed load
/// and creepages) the lateral displacement y and the roll. [`Chain::expand`] turns them into
/// partials in the inputs.
#[derive(Debug, Clone, Copy, Default)]
struct Sens {
    n: Pair,
    xi_x: Pair,
    xi_y: Pair,
    spin: Pair,
    y: Pair,
    roll: Pair,
}

impl Sens {
    /// Direct partials in y alone.
    fn in_y(y: Pair) -> Self {
        Self {
            y,
            ..Self::default()
        }
    }

    /// `a s + b t`.
    #[inline]
    fn lin(a: Pair, s: &Self, b: Pair, t: &Self) -> Self {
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
    fn scale(a: Pair, s: &Self) -> Self {
        Self {
            n: a * s.n,
            xi_x: a * s.xi_x,
            xi_y: a * s.xi_y,
            spin: a * s.spin,
            y: a * s.y,
            roll: a * s.roll,
        }
    }

    /// Per lane `a` where `m` is true, `b` elsewhere.
    #[inline]
    fn select(m: Mask, a: &Self, b: &Self) -> Self {
        Self {
            n: m.select(a.n, b.n),
            xi_x: m.select(a.xi_x, b.xi_x),
            xi_y: m.select(a.xi_y, b.xi_y),
            spin: m.select(a.spin, b.spin),
            y: m.select(a.y, b.y),
            roll: m.select(a.roll, b.roll),
        }
    }

    /// From a creep law's partials in (N, y at fixed N, ξx, ξy, φ), of creepages scaled by
    /// `k`, zero in the lanes where `m` is false.
    #[inline]
    fn of_law(p: &[Pair; 5], k: f64, m: Mask) -> Self {
        Self {
            n: m.or_zero(p[0]),
            y: m.or_zero(p[1]),
            xi_x: m.or_zero(k * p[2]),
            xi_y: m.or_zero(k * p[3]),
            spin: m.or_zero(k * p[4]),
            roll: ZERO,
        }
    }
}

/// The partials of both contacts' intermediates in the inputs, each in the few inputs it
/// depends on.
#[derive(Debug, Clone, Copy, Default)]
struct Chain {
    /// ∂N/∂(y, z, roll, load).
    n: [Pair; 4],
    /// ∂ξx/∂(y, ẋ, θ̇, ψ̇).
    xi_x: [Pair; 4],
    /// ∂ξy/∂(y, ψ, ẏ, ż, φ̇).
    xi_y: [Pair; 5],
    /// ∂φ/∂(y, roll, θ̇, ψ̇).
    spin: [Pair; 4],
}

impl Chain {
    /// The partials in the inputs of a quantity whose partials in the intermediates are `s`.
    #[inline]
    fn expand(&self, s: &Sens) -> [Pair; NIN] {
        let (n, x, y, p) = (&self.n, &self.xi_x, &self.xi_y, &self.spin);
        let mut r = [ZERO; NIN];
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

/// sin and cos of both wheels' contact angles: for |γ| ≤ 1.25 rad their Taylor polynomials
/// in γ² to degree 21 and 20 (the next terms are below 1e-18 there), to a few ulps of the
/// library's (a test checks), about a fifth of its instructions; if either angle is wider,
/// both go to `f64::sin_cos`.
#[inline]
fn sin_cos_angle(x: Pair) -> (Pair, Pair) {
    let (x0, x1) = (x.lane(0), x.lane(1));
    if !(x0.abs() <= SIN_COS_RANGE && x1.abs() <= SIN_COS_RANGE) {
        let [(s0, c0), (s1, c1)] = [x0.sin_cos(), x1.sin_cos()];
        return (Pair::new(s0, s1), Pair::new(c0, c1));
    }
    let (ks, kc) = &SIN_COS_TAYLOR;
    let x2 = x * x;
    let (mut s, mut c) = (Pair::splat(ks[10]), Pair::splat(kc[10]));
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
        let (s, c) = sin_cos_angle(Pair::new(x, -0.5 * x));
        for (lane, x) in [x, -0.5 * x].into_iter().enumerate() {
            let (s0, c0) = x.sin_cos();
            let (s, c) = (s.lane(lane), c.lane(lane));
            assert!(
                (s - s0).abs() <= 3.0 * f64::EPSILON * s0.abs().max(1e-300),
                "sin {x}: {s} vs {s0}"
            );
            assert!(
                (c - c0).abs() <= 3.0 * f64::EPSILON * c0.abs(),
                "cos {x}: {c} vs {c0}"
            );
        }
    }
    let (s, c) = sin_cos_angle(Pair::new(0.1, 2.0));
    assert_eq!((s.lane(1), c.lane(1)), 2.0f64.sin_cos());
    assert_eq!((s.lane(0), c.lane(0)), 0.1f64.sin_cos());
    assert!(sin_cos_angle(Pair::new(0.1, f64::NAN)).0.lane(1).is_nan());
}

/// The creep laws the hand-derived kernel covers.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Law {
    Linear,
    JohnsonVermeulen,
    ShenHedrickElkins,
}

/// Both wheels' geometry and Hertz shape (lanes: left, right), each with its derivative in
/// y (`d_…`).
#[derive(Debug, Clone, Copy)]
struct Wheels {
    r: Pair,
    d_r: Pair,
    gamma: Pair,
    d_gamma: Pair,
    yc: Pair,
    d_yc: Pair,
    l: Pair,
    d_l: Pair,
    sg: Pair,
    d_sg: Pair,
    cg: Pair,
    d_cg: Pair,
    /// Hertz constant K_H, ellipse factors m_x, m_y, c (a = m_x (c N)^{1/3}) and
    /// h = 1/(r_δ (A+B)) (α² = h u).
    k: Pair,
    d_k: Pair,
    mx: Pair,
    d_mx: Pair,
    my: Pair,
    d_my: Pair,
    cc: Pair,
    d_cc: Pair,
    h: Pair,
    /// Kalker's C11, C22, C23, C33 at m_x/m_y.
    kc: [Pair; 4],
    d_kc: [Pair; 4],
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

    /// Both wheels' geometry and Hertz shape.
    #[inline]
    fn wheels<const JAC: bool>(&self, cols: &[(f64, f64); PACKED], y_r: f64) -> Wheels {
        let base = [packed_wheel(0), packed_wheel(1)];
        // column k of both wheels, and its slope
        let col = |k: usize| {
            let [a, b] = base.map(|b| cols[b + k]);
            (Pair::new(a.0, b.0), Pair::new(a.1, b.1))
        };
        let [(r, d_r), (gamma, d_gamma), (yc, d_yc)] = [col(0), col(1), col(2)];
        let (sg, cg) = sin_cos_angle(gamma);
        // Hertz's shape and Kalker's coefficients wheel by wheel (table lookups), with their
        // y-derivatives; outside Hertz theory NaN (as the general kernel)
        let shape = base.map(|b| {
            let [(ra, d_ra), (rb, d_rb)] = [cols[b + 3], cols[b + 4]];
            let (a_curv, d_a) = (ra * 0.5, d_ra * 0.5);
            let (b_curv, d_b) = if rb * 0.5 > B_MIN {
                (rb * 0.5, d_rb * 0.5)
            } else {
                (B_MIN, 0.0)
            };
            if JAC {
                self.contact_shape(Dual64::new(a_curv, d_a), Dual64::new(b_curv, d_b))
                    .map_or([(f64::NAN, f64::NAN); 9], |v| v.map(|d| (d.re, d.eps)))
            } else {
                self.contact_shape(a_curv, b_curv)
                    .map_or([(f64::NAN, f64::NAN); 9], |v| v.map(|v| (v, 0.0)))
            }
        });
        let [k, mx, my, cc, h, c11, c22, c23, c33] = std::array::from_fn(|j| {
            let [a, b] = [shape[0][j], shape[1][j]];
            (Pair::new(a.0, b.0), Pair::new(a.1, b.1))
        });
        Wheels {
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
            k: k.0,
            d_k: k.1,
            mx: mx.0,
            d_mx: mx.1,
            my: my.0,
            d_my: my.1,
            cc: cc.0,
            d_cc: cc.1,
            h: h.0,
            kc: [c11.0, c22.0, c23.0, c33.0],
            d_kc: [c11.1, c22.1, c23.1, c33.1],
        }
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
    /// input (varying or not), in the `rows` asked for (the others are left as they were).
    pub(super) fn hand_derived<const JAC: bool>(
        &self,
        x: &[f64; NIN],
        out: &mut [f64],
        jac: &mut [f64],
        rows: Rows,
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
        let w = self.wheels::<JAC>(&packed, y_r);
        // the side: +1 left, −1 right
        let si = Pair::new(1.0, -1.0);

        // normal loads, the approaches that give them, and their partials in (y, z, roll, Q)
        let gap = dz - dphi * w.l;
        let approach = gap * w.cg;
        // ∂/∂(y, z, roll)
        let g_approach = [
            w.cg * (d_ztab + w.l * d_roll - dphi * w.d_l) + gap * w.d_cg,
            -w.cg,
            -w.cg * w.l,
        ];
        let normal;
        let u;
        let mut chain = Chain::default();
        if self.elastic {
            let pressed = approach.gt(ZERO);
            let root = approach.sqrt();
            let pow15 = approach * root;
            u = pressed.or_zero(approach);
            normal = pressed.or_zero(w.k * pow15);
            if JAC {
                let s = 1.5 * w.k * root;
                let g = &g_approach;
                chain.n = [
                    pressed.or_zero(s * g[0] + pow15 * w.d_k),
                    pressed.or_zero(s * g[1]),
                    pressed.or_zero(s * g[2]),
                    ZERO,
                ];
            }
        } else {
            // Σ N_i cos γ_i = load with offsets Δ_i = −(φ_r − φ_tab) l_i cos γ_i
            let d = -(dphi * w.l * w.cg);
            let (k, cg) = (w.k, w.cg);
            let qs = [
                load,
                d.lane(0),
                d.lane(1),
                k.lane(0),
                k.lane(1),
                cg.lane(0),
                cg.lane(1),
            ];
            let mut j = [0.0; 14];
            let (nq, uq) = QuasiStaticNormalFn::evaluate(&qs, JAC.then_some(&mut j[..]));
            (normal, u) = (Pair(nq), Pair(uq));
            if JAC {
                // ∂Δ_i/∂y and ∂Δ_i/∂roll
                let dd_y = w.l * w.cg * d_roll - dphi * (w.d_l * w.cg + w.l * w.d_cg);
                let dd_roll = -w.l * w.cg;
                // ∂N_i/∂(Q, Δ_l, Δ_r, K_l, K_r, cos γ_l, cos γ_r), lane i
                let jq = |m: usize| Pair::new(j[m], j[7 + m]);
                chain.n = [
                    jq(1) * dd_y.lane(0)
                        + jq(2) * dd_y.lane(1)
                        + jq(3) * w.d_k.lane(0)
                        + jq(4) * w.d_k.lane(1)
                        + jq(5) * w.d_cg.lane(0)
                        + jq(6) * w.d_cg.lane(1),
                    ZERO,
                    jq(1) * dd_roll.lane(0) + jq(2) * dd_roll.lane(1),
                    jq(0),
                ];
            }
        }

        // creepages
        let (v, om) = (self.speed, self.spin);
        let inv_v = 1.0 / v;
        let omega_x = phidot - psi * om;
        let omega_y = thetadot + om;
        let omega_z = psidot + phi_r * om;
        let ks = self.creep_scale;
        let (r, l, sg, cg) = (w.r, w.l, w.sg, w.cg);
        let n = normal;
        let vx = xdot + v - omega_y * r - psidot * l;
        let vy = ydot + omega_x * r;
        let vz = zdot + phidot * l;
        let xi_x = vx * inv_v;
        let xi_y = (vy * cg + vz * sg * si) * inv_v;
        let spin = (omega_y * sg * (-si) + omega_z * cg) * inv_v;
        if JAC {
            chain.xi_x = [
                -(omega_y * w.d_r + psidot * w.d_l) * inv_v,
                Pair::splat(inv_v),
                -r * inv_v,
                -l * inv_v,
            ];
            chain.xi_y = [
                (omega_x * w.d_r * cg + vy * w.d_cg + si * (phidot * w.d_l * sg + vz * w.d_sg))
                    * inv_v,
                -om * r * cg * inv_v,
                cg * inv_v,
                sg * si * inv_v,
                (r * cg + l * sg * si) * inv_v,
            ];
            chain.spin = [
                (-si * omega_y * w.d_sg + omega_z * w.d_cg) * inv_v,
                om * cg * inv_v,
                -si * sg * inv_v,
                cg * inv_v,
            ];
        }

        // the ellipse and the creep law
        let loaded = n.gt(ZERO);
        let alpha = (u * w.h).sqrt();
        // α's partials in N and in y at fixed N, as for α = (c N)^{1/3}
        let alpha_n = alpha / (3.0 * n);
        let alpha_y = alpha * w.d_cc / (3.0 * w.cc);
        let semi_a = loaded.or_zero(w.mx * alpha);
        let semi_b = loaded.or_zero(w.my * alpha);
        let limit = self.friction * n;
        let mut creeping = Mask::splat(self.creep_forces)
            .and(semi_a.gt(ZERO))
            .and(semi_b.gt(ZERO));
        if law != Law::Linear {
            creeping = creeping.and(limit.le(ZERO).not());
        }
        let (mut fx, mut fy, mut mz) = (ZERO, ZERO, ZERO);
        let (mut s_fx, mut s_fy, mut s_mz) = (Sens::default(), Sens::default(), Sens::default());
        if creeping != Mask::splat(false) {
            let c2 = semi_a * semi_b;
            let ellipse = Ellipse {
                a: semi_a,
                b: semi_b,
                c2_n: if JAC {
                    2.0 * c2 * alpha_n / alpha
                } else {
                    ZERO
                },
                c2_y: if JAC {
                    alpha * alpha * (w.d_mx * w.my + w.mx * w.d_my) + 2.0 * c2 * alpha_y / alpha
                } else {
                    ZERO
                },
                kc: w.kc,
                d_kc: w.d_kc,
                shear: self.mechanics.material().shear,
            };
            let (f, p) =
                creep_law::<JAC>(law, &ellipse, [xi_x * ks, xi_y * ks, spin * ks], n, limit);
            (fx, fy, mz) = (
                creeping.or_zero(f[0]),
                creeping.or_zero(f[1]),
                creeping.or_zero(f[2]),
            );
            if JAC {
                (s_fx, s_fy, s_mz) = (
                    Sens::of_law(&p[0], ks, creeping),
                    Sens::of_law(&p[1], ks, creeping),
                    Sens::of_law(&p[2], ks, creeping),
                );
            }
        }

        // force of the rail on the wheel in the track frame: Fx x̂ + Fy t + N n
        let fy_t = fy * cg - n * sg * si;
        let fz_t = fy * sg * si + n * cg;
        // at the contact point (0, l, −(r − φ_r l)) from the wheelset centre, with the spin
        // moment Mz n about the normal n = (0, −s sin γ, cos γ)
        let arm_z = -(r - phi_r * l);
        let moments = [
            l * fz_t - arm_z * fy_t,
            arm_z * fx - mz * sg * si,
            mz * cg - l * fx,
        ];
        let force = [fx, fy_t, fz_t, moments[0], moments[1], moments[2]];
        let y_force = -fy_t * si;
        let q_force = fz_t;
        let q_big = q_force.gt(Pair::splat(Q_SMALL));
        let q_clamped = q_big.select(q_force, Pair::splat(Q_SMALL));
        let yq = y_force / q_clamped;
        let wheel_outputs = [
            n, fx, fy, mz, xi_x, xi_y, spin, y_force, q_force, yq, r, w.gamma, w.yc, semi_a,
            semi_b, approach,
        ];
        let nw = WHEEL_QUANTITIES.len();
        for i in 0..2 {
            let base = output::WHEEL + i * nw;
            for (o, q) in out[base..base + nw].iter_mut().zip(&wheel_outputs) {
                *o = q.lane(i);
            }
        }
        for (o, f) in out[..6].iter_mut().zip(&force) {
            *o = f.sum();
        }
        out[output::SUM_Y] = -fy_t.sum();
        out[output::ROLL_TABLE] = roll_tab;
        out[output::Z_TABLE] = z_tab;
        out[output::HERTZ_CONSTANT] = w.k.lane(0);
        out[output::HERTZ_CONSTANT + 1] = w.k.lane(1);
        if !JAC {
            return;
        }

        // the partials in the intermediates, then in the inputs
        let s_n = Sens {
            n: Pair::splat(1.0),
            ..Sens::default()
        };
        let mut s_fy_t = Sens::lin(cg, &s_fy, -sg * si, &s_n);
        s_fy_t.y = s_fy_t.y + (fy * w.d_cg - n * w.d_sg * si);
        let mut s_fz_t = Sens::lin(sg * si, &s_fy, cg, &s_n);
        s_fz_t.y = s_fz_t.y + (fy * w.d_sg * si + n * w.d_cg);
        // the arm's partial in y (in the roll: l)
        let arm_y = -(w.d_r - phi_r * w.d_l);
        let mut s_mx = Sens::lin(l, &s_fz_t, -arm_z, &s_fy_t);
        s_mx.y = s_mx.y + (fz_t * w.d_l - fy_t * arm_y);
        s_mx.roll = s_mx.roll - fy_t * l;
        let mut s_my = Sens::lin(arm_z, &s_fx, -sg * si, &s_mz);
        s_my.y = s_my.y + (fx * arm_y - mz * w.d_sg * si);
        s_my.roll = s_my.roll + fx * l;
        let mut s_mz_w = Sens::lin(cg, &s_mz, -l, &s_fx);
        s_mz_w.y = s_mz_w.y + (mz * w.d_cg - fx * w.d_l);
        for (k, s) in [s_fx, s_fy_t, s_fz_t, s_mx, s_my, s_mz_w]
            .iter()
            .enumerate()
        {
            if !rows.forces[k] {
                continue;
            }
            let e = chain.expand(s);
            for (d, e) in jac[k * NIN..(k + 1) * NIN].iter_mut().zip(e) {
                *d = e.sum();
            }
        }
        if !rows.channels {
            return;
        }
        let k = output::SUM_Y;
        let e = chain.expand(&Sens::scale(Pair::splat(-1.0), &s_fy_t));
        for (d, e) in jac[k * NIN..(k + 1) * NIN].iter_mut().zip(e) {
            *d = e.sum();
        }
        let s_y_force = Sens::scale(-si, &s_fy_t);
        let s_yq = Sens::select(
            q_big,
            &Sens::lin(1.0 / q_clamped, &s_y_force, -yq / q_clamped, &s_fz_t),
            &Sens::scale(Pair::splat(1.0 / Q_SMALL), &s_y_force),
        );
        let (mut s_a, mut s_b) = (Sens::default(), Sens::default());
        (s_a.n, s_a.y) = (
            loaded.or_zero(w.mx * alpha_n),
            loaded.or_zero(w.mx * alpha_y + w.d_mx * alpha),
        );
        (s_b.n, s_b.y) = (
            loaded.or_zero(w.my * alpha_n),
            loaded.or_zero(w.my * alpha_y + w.d_my * alpha),
        );
        let one = Pair::splat(1.0);
        let channel_rows = [
            s_n,
            s_fx,
            s_fy,
            s_mz,
            Sens {
                xi_x: one,
                ..Sens::default()
            },
            Sens {
                xi_y: one,
                ..Sens::default()
            },
            Sens {
                spin: one,
                ..Sens::default()
            },
            s_y_force,
            s_fz_t,
            s_yq,
            Sens::in_y(w.d_r),
            Sens::in_y(w.d_gamma),
            Sens::in_y(w.d_yc),
            s_a,
            s_b,
        ];
        let mut g = [ZERO; NIN];
        (g[input::Y], g[input::Z], g[input::ROLL]) = (g_approach[0], g_approach[1], g_approach[2]);
        let approach_row = [g];
        for (q, e) in channel_rows
            .iter()
            .map(|s| chain.expand(s))
            .chain(approach_row)
            .enumerate()
        {
            for i in 0..2 {
                let k = output::WHEEL + i * nw + q;
                for (d, e) in jac[k * NIN..(k + 1) * NIN].iter_mut().zip(e) {
                    *d = e.lane(i);
                }
            }
        }
        // the rows of quantities of y alone
        jac[output::ROLL_TABLE * NIN..].fill(0.0);
        jac[output::ROLL_TABLE * NIN + input::Y] = d_roll;
        jac[output::Z_TABLE * NIN + input::Y] = d_ztab;
        jac[output::HERTZ_CONSTANT * NIN + input::Y] = w.d_k.lane(0);
        jac[(output::HERTZ_CONSTANT + 1) * NIN + input::Y] = w.d_k.lane(1);
    }
}

/// The contact ellipse as the creep law sees it: its semi-axes, c² = ab's partials in N and in
/// y at fixed N, Kalker's coefficients with their y-derivatives, the shear modulus.
struct Ellipse {
    a: Pair,
    b: Pair,
    c2_n: Pair,
    c2_y: Pair,
    kc: [Pair; 4],
    d_kc: [Pair; 4],
    shear: f64,
}

/// Kalker's linear law (`ContactMechanics::creep_forces_with_coefficients`), optionally
/// saturated at the friction limit μN: [Fx, Fy, Mz] from the (scaled) creepages `xi`, and
/// with `JAC` their partials in (N, y at fixed N, ξx, ξy, φ).
#[inline]
fn creep_law<const JAC: bool>(
    law: Law,
    e: &Ellipse,
    xi: [Pair; 3],
    n: Pair,
    limit: Pair,
) -> ([Pair; 3], [[Pair; 5]; 3]) {
    let [c11, c22, c23, c33] = e.kc;
    let g = e.shear;
    // f_jk = G C_jk c^p, c = √(ab): `KalkerCoefficients::dimensional`, lane by lane
    let c2 = e.a * e.b;
    let c1 = c2.sqrt();
    let (f11, f22, f23, f33) = (
        c2 * c11 * g,
        c2 * c22 * g,
        c2 * c1 * c23 * g,
        c2 * c2 * c33 * g,
    );
    let [kx, ky, sp] = xi;
    let spin = law != Law::JohnsonVermeulen;
    let fx0 = -f11 * kx;
    let (fy0, mz0) = if spin {
        (-f22 * ky - f23 * sp, f23 * ky - f33 * sp)
    } else {
        (-f22 * ky, ZERO)
    };
    let (mut px, mut py, mut pm) = ([ZERO; 5], [ZERO; 5], [ZERO; 5]);
    if JAC {
        let [d11, d22, d23, d33] = e.d_kc;
        // (∂/∂N, ∂/∂y) of f_jk = G C_jk c^p for c^p = c², c³, c⁴ (p(c²)^{p/2−1} ∂c²)
        let pf = |cj: Pair, dj: Pair, pow_c: Pair, d_pow_c: Pair| {
            [
                g * cj * d_pow_c * e.c2_n,
                g * (cj * d_pow_c * e.c2_y + pow_c * dj),
            ]
        };
        let one = Pair::splat(1.0);
        let p11 = pf(c11, d11, c2, one);
        let p22 = pf(c22, d22, c2, one);
        px = [-kx * p11[0], -kx * p11[1], -f11, ZERO, ZERO];
        if spin {
            let p23 = pf(c23, d23, c2 * c1, 1.5 * c1);
            let p33 = pf(c33, d33, c2 * c2, 2.0 * c2);
            py = [
                -ky * p22[0] - sp * p23[0],
                -ky * p22[1] - sp * p23[1],
                ZERO,
                -f22,
                -f23,
            ];
            pm = [
                ky * p23[0] - sp * p33[0],
                ky * p23[1] - sp * p33[1],
                ZERO,
                f23,
                -f33,
            ];
        } else {
            py = [-ky * p22[0], -ky * p22[1], ZERO, -f22, ZERO];
        }
    }
    if law == Law::Linear {
        return ([fx0, fy0, mz0], [px, py, pm]);
    }
    // the saturation cubic of `creep_force::saturation_ratio`: ε(u), u = F0/(μN), ε = 1 where
    // there is no creep force
    let f0_sq = fx0 * fx0 + fy0 * fy0;
    let some = f0_sq.gt(ZERO);
    let f0 = f0_sq.sqrt();
    let u = f0 / limit;
    let cubic = u.le(Pair::splat(3.0));
    let eps = some.select(
        cubic.select(1.0 - u / 3.0 + u * u / 27.0, 1.0 / u),
        Pair::splat(1.0),
    );
    let mut p_eps = [ZERO; 5];
    if JAC {
        let d_eps = cubic.select(-1.0 / 3.0 + 2.0 * u / 27.0, -1.0 / (u * u));
        // ∂u = (Fx0 ∂Fx0 + Fy0 ∂Fy0)/(F0 μN) − u ∂N/N
        let w = 1.0 / (f0 * limit);
        p_eps = std::array::from_fn(|v| some.or_zero(d_eps * (fx0 * px[v] + fy0 * py[v]) * w));
        p_eps[0] = p_eps[0] - some.or_zero(d_eps * u / n);
    }
    let sat = |f0: Pair, p: &[Pair; 5]| -> [Pair; 5] {
        std::array::from_fn(|v| eps * p[v] + f0 * p_eps[v])
    };
    let partials = if JAC {
        [sat(fx0, &px), sat(fy0, &py), sat(mz0, &pm)]
    } else {
        [[ZERO; 5]; 3]
    };
    ([fx0 * eps, fy0 * eps, mz0 * eps], partials)
}
