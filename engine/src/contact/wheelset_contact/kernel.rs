//! The generic kernel of [`WheelsetContactFn`]: both wheels' contact for every
//! configuration, generic over the [`KernelScalar`] (values, or values with their gradient).

use super::adapters::{CreepFn, HertzShapeFn, QuasiStaticNormalFn, TabulatedCreepFn};
use super::function::WheelsetContactFn;
use super::grad::KernelScalar;
use super::layout::{B_MIN, NIN, NOUT, Q_SMALL, WHEEL_QUANTITIES, output};
use crate::contact::columns::ColumnTable;
use crate::expr::{ExternalFn, TableKind};

/// `f` at `args`: values, and with derivatives the partials chained to the kernel's inputs.
#[inline]
fn call<D: KernelScalar, const K: usize, const M: usize>(
    f: &dyn ExternalFn,
    args: [D; K],
) -> [D; M] {
    let x: [f64; K] = args.map(|a| a.re());
    let mut out = [0.0; M];
    if D::DERIVATIVES {
        let mut jac = [0.0; 64];
        f.eval(&x, &mut out, Some(&mut jac[..K * M]));
        std::array::from_fn(|o| D::lift(out[o], &jac[o * K..o * K + K], &args))
    } else {
        f.eval(&x, &mut out, None);
        out.map(D::constant)
    }
}

/// A quantity of a contact-table column at the lateral displacement `y` (segment `k`, local
/// `t`): its value (`TableKind::Value`) or slope (`TableKind::D1`); with derivatives, lifted
/// with the next derivative of the column.
#[inline]
fn column_at<D: KernelScalar>(c: &ColumnTable, (k, t): (usize, f64), kind: TableKind, y: D) -> D {
    let v = c.eval_in(k, t, kind);
    if D::DERIVATIVES {
        let next = match kind {
            TableKind::Value => TableKind::D1,
            _ => TableKind::D2,
        };
        D::lift(v, &[c.eval_in(k, t, next)], &[y])
    } else {
        D::constant(v)
    }
}

/// A contact-table column's value at `y`.
#[inline]
fn column<D: KernelScalar>(c: &ColumnTable, at: (usize, f64), y: D) -> D {
    column_at(c, at, TableKind::Value, y)
}

/// A contact-table column's slope at `y`.
#[inline]
fn column_slope<D: KernelScalar>(c: &ColumnTable, at: (usize, f64), y: D) -> D {
    column_at(c, at, TableKind::D1, y)
}

impl WheelsetContactFn {
    pub(super) fn outputs<D: KernelScalar>(&self, x: &[D; NIN], out: &mut [D; NOUT]) {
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
        let zero = D::constant(0.0);
        // every column of a contact table shares its grid
        let at = c.roll.segment(y_r.re());
        let roll_tab = column(&c.roll, at, y_r);
        let z_tab = column(&c.z, at, y_r);
        let dphi = phi_r - roll_tab;
        let dz = z_tab - z_r;

        let hertz = HertzShapeFn {
            material: self.material,
        };
        let mut r = [zero; 2];
        let mut l = [zero; 2];
        let mut gamma = [zero; 2];
        let mut yc = [zero; 2];
        let mut cg = [zero; 2];
        let mut sg = [zero; 2];
        let mut k = [zero; 2];
        // Hertz's ellipse factors m_x, m_y, c, or the tabulated N0, a0, b0, C11, C22, C23
        let mut ellipse = [[zero; 3]; 2];
        let mut tab_mech = [[zero; 6]; 2];
        let mut approach = [zero; 2];
        for i in 0..2 {
            r[i] = column(&c.radius[i], at, y_r);
            gamma[i] = column(&c.gamma[i], at, y_r);
            yc[i] = column(&c.y_contact[i], at, y_r);
            l[i] = yc[i] - y_r;
            (sg[i], cg[i]) = gamma[i].sin_cos();
            if let Some(tm) = &c.tabulated {
                // tabulated mechanics: K = N0/q0^{3/2} (Hertz through the tabulated state)
                let n0 = column(&tm.normal[i], at, y_r);
                let q0 = column(&tm.penetration[i], at, y_r);
                k[i] = n0 / q0.powf(1.5);
                tab_mech[i] = [
                    n0,
                    column(&tm.semi_a[i], at, y_r),
                    column(&tm.semi_b[i], at, y_r),
                    column(&tm.c11[i], at, y_r),
                    column(&tm.c22[i], at, y_r),
                    column(&tm.c23[i], at, y_r),
                ];
            } else {
                let a_curv = column(&c.curvature_rolling[i], at, y_r) * 0.5;
                let b_raw = column(&c.curvature_lateral[i], at, y_r) * 0.5;
                let b_curv = if b_raw.re() > B_MIN {
                    b_raw
                } else {
                    D::constant(B_MIN)
                };
                let [kh, mx, my, cc] = call::<D, 2, 4>(&hertz, [a_curv, b_curv]);
                k[i] = kh;
                ellipse[i] = [mx, my, cc];
            }
            // approach along the normal: δn = [(z_tab − z_r) − (φ_r − φ_tab) l] cos γ
            approach[i] = (dz - dphi * l[i]) * cg[i];
        }

        let mut normal = [zero; 2];
        if self.elastic {
            for i in 0..2 {
                let u = approach[i];
                normal[i] = if u.re() > 0.0 {
                    k[i] * (u * u.sqrt())
                } else {
                    zero
                };
            }
        } else {
            // Σ N_i cos γ_i = load, around a common approach with offsets
            // Δ_i = −(φ_r − φ_tab) l_i cos γ_i
            let d = [0, 1].map(|i| -(dphi * l[i] * cg[i]));
            normal = call::<D, 7, 2>(
                &QuasiStaticNormalFn,
                [load, d[0], d[1], k[0], k[1], cg[0], cg[1]],
            );
        }
        if self.normal_damping > 0.0 {
            // −c δ̇n along the normal, δ̇n the total time derivative of the approach:
            // ∂δ/∂y_r ẏ_r + ∂δ/∂z_r ż_r + ∂δ/∂φ_r φ̇_r
            let droll = column_slope(&c.roll, at, y_r);
            let dztab = column_slope(&c.z, at, y_r);
            for i in 0..2 {
                let dyc = column_slope(&c.y_contact[i], at, y_r);
                let dgamma = column_slope(&c.gamma[i], at, y_r);
                let dl = dyc - D::constant(1.0);
                let d_dy = (dztab + droll * l[i] - dphi * dl) * cg[i]
                    - (dz - dphi * l[i]) * sg[i] * dgamma;
                let rate = d_dy * ydot - cg[i] * zdot - l[i] * cg[i] * phidot;
                let n = normal[i] + rate * self.normal_damping;
                normal[i] = if n.re() > 0.0 { n } else { zero };
            }
        }

        // creepages, creep forces and the forces on the wheelset
        let (v, om) = (self.speed, self.spin);
        let inv_v = 1.0 / v;
        let omega_x = phidot - psi * om;
        let omega_y = thetadot + om;
        let omega_z = psidot + phi_r * om;
        let mut force = [zero; 6];
        let mut fy_sum = zero;
        let tab_creep = TabulatedCreepFn {
            mechanics: &self.mechanics,
            friction: self.friction,
            creep_scale: self.creep_scale,
        };
        let creep = CreepFn {
            mechanics: &self.mechanics,
            friction: self.friction,
            creep_scale: self.creep_scale,
        };
        for i in 0..2 {
            let si = if i == 0 { 1.0 } else { -1.0 };
            // material velocity of the wheel at the contact
            let vx = xdot + v - omega_y * r[i] - psidot * l[i];
            let vy = ydot + omega_x * r[i];
            let vz = zdot + phidot * l[i];
            let xi_x = vx * inv_v;
            let xi_y = (vy * cg[i] + vz * sg[i] * si) * inv_v;
            let spin = (omega_y * sg[i] * (-si) + omega_z * cg[i]) * inv_v;
            let [fx, fy, mz, semi_a, semi_b] = if c.tabulated.is_some() {
                let [n0, a0, b0, c11, c22, c23] = tab_mech[i];
                call::<D, 10, 5>(
                    &tab_creep,
                    [normal[i], n0, a0, b0, c11, c22, c23, xi_x, xi_y, spin],
                )
            } else {
                let [mx, my, cc] = ellipse[i];
                call::<D, 7, 5>(&creep, [normal[i], mx, my, cc, xi_x, xi_y, spin])
            };
            let (fx, fy, mz) = if self.creep_forces {
                (fx, fy, mz)
            } else {
                (zero, zero, zero)
            };
            // force of the rail on the wheel in the track frame: Fx x̂ + Fy t + N n
            let fy_t = fy * cg[i] - normal[i] * sg[i] * si;
            let fz_t = fy * sg[i] * si + normal[i] * cg[i];
            // at the contact point (0, l, −(r − φ_r l)) from the wheelset centre, with the spin
            // moment Mz n about the normal n = (0, −s sin γ, cos γ)
            let arm_z = -(r[i] - phi_r * l[i]);
            force[0] += fx;
            force[1] += fy_t;
            force[2] += fz_t;
            force[3] += l[i] * fz_t - arm_z * fy_t;
            force[4] += arm_z * fx - mz * sg[i] * si;
            force[5] += mz * cg[i] - l[i] * fx;
            fy_sum += fy_t;
            // Y: lateral force of the wheel on the rail, positive outward (away from the
            // track centre); Q: its vertical force on the rail; Y/Q with Q clamped at 1 N
            let y_force = -fy_t * si;
            let q_force = fz_t;
            let yq = y_force
                / if q_force.re() > Q_SMALL {
                    q_force
                } else {
                    D::constant(Q_SMALL)
                };
            let base = output::WHEEL + i * WHEEL_QUANTITIES.len();
            out[base..base + WHEEL_QUANTITIES.len()].copy_from_slice(&[
                normal[i],
                fx,
                fy,
                mz,
                xi_x,
                xi_y,
                spin,
                y_force,
                q_force,
                yq,
                r[i],
                gamma[i],
                yc[i],
                semi_a,
                semi_b,
                approach[i],
            ]);
        }
        out[..6].copy_from_slice(&force);
        out[output::SUM_Y] = -fy_sum;
        out[output::ROLL_TABLE] = roll_tab;
        out[output::Z_TABLE] = z_tab;
        out[output::HERTZ_CONSTANT] = k[0];
        out[output::HERTZ_CONSTANT + 1] = k[1];
    }
}
