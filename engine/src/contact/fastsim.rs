//! FASTSIM: Kalker's simplified theory of rolling contact (J.J. Kalker, "A fast algorithm for
//! the simplified theory of rolling contact", Vehicle System Dynamics 11(1):1–13, 1982).
//!
//! The elastic half-spaces are replaced by independent springs (surface displacement =
//! flexibility × traction). The ellipse is cut into strips parallel to the rolling
//! direction; along each strip the traction is integrated from the leading edge (zero
//! traction) toward the trailing edge, and wherever it exceeds the traction bound μ p_n of the
//! parabolic pressure p_n = (2N/(πab))(1 − x²/a² − y²/b²) it is scaled back onto it (local
//! slip). Three flexibilities L1, L2, L3 (for ξx, ξy and spin) are chosen so that the
//! small-creepage limit reproduces Kalker's linear f11, f22, f23 (Kalker 1990, §5.2;
//! L1 = 8a/(3GC11), L2 = 8a/(3GC22), L3 = πa√(a/b)/(4GC23): `docs/sources.md` \[Kalker 1982\]).
//!
//! The core works in Kalker's normalised variables on the unit circle; [`fastsim`] maps
//! dimensional creepages onto it. Everything is generic over a `num_dual` scalar: the
//! slip/adhesion decision is made per element on the real part, and derivatives follow the
//! active branch, so dual numbers give the exact Jacobian of the discretised law.
//!
//! It does not compute the contact ellipse (`hertz`) nor the coefficients (`kalker`).

use std::f64::consts::PI;

use nalgebra::{Const, U1};
use num_dual::{Derivative, DualNum, DualSVec64};

use super::kalker::KalkerCoefficients;
use super::tangential::CreepForces;

/// How the ellipse is cut into strips.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StripLayout {
    /// `ny` strips of equal width (the usual choice in dynamics: smooth in the inputs).
    Uniform,
    /// Kalker's (1982) layout: for small creepage, strips end on the line where the
    /// longitudinal slip ξx − φy changes sign, and the strip next to it is halved until it is
    /// narrower than 2·`tol` (normalised units); for large creepage ⌊ny⌋+1 equal strips.
    /// For reproducing the paper's cases.
    Kalker1982 { tol: f64 },
}

/// Discretisation of the contact ellipse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastsimGrid {
    /// Elements per strip (along the rolling direction).
    pub nx: usize,
    /// Strips across the ellipse (uniform layout: exactly; Kalker's layout: about).
    pub ny: usize,
    pub layout: StripLayout,
}

impl FastsimGrid {
    /// `nx` elements along each of `ny` strips of equal width.
    pub fn uniform(nx: usize, ny: usize) -> Self {
        Self {
            nx: nx.max(1),
            ny: ny.max(1),
            layout: StripLayout::Uniform,
        }
    }
}

impl Default for FastsimGrid {
    /// 20 × 20 elements: about 1 % discretisation error on the forces (see the tests).
    fn default() -> Self {
        Self::uniform(20, 20)
    }
}

/// Kalker's normalised creepages on the unit circle (x' = x/a, y' = y/b, traction divided by
/// μ·2N/(πab)): slip (ux − fx y', uy + fy x') per unit normalised rolling distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalisedCreep<D> {
    pub ux: D,
    pub uy: D,
    pub fx: D,
    pub fy: D,
}

/// Normalised FASTSIM results: forces / (μN) and the two parts of the spin moment,
/// Mz = μN (a·mx − b·my).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalisedForces<D> {
    /// Fx / (μN).
    pub tx: D,
    /// Fy / (μN).
    pub ty: D,
    /// (2/π) ∫ x' P_y dA'.
    pub mx: D,
    /// (2/π) ∫ y' P_x dA'.
    pub my: D,
}

/// Integrate one strip at height `y` of width `dy` with `nx` elements, adding to `acc`
/// = [Σ P_x dA, Σ P_y dA, Σ x P_y dA, Σ y P_x dA].
#[inline]
fn integrate_strip<D: DualNum<Primitive = f64> + Copy>(
    y: D,
    dy: D,
    nx: usize,
    c: &NormalisedCreep<D>,
    acc: &mut [D; 4],
) {
    let bound_y = D::one() - y * y;
    let half_length = bound_y.sqrt();
    let dx = half_length * (2.0 / nx as f64);
    let area = dx * dy;
    // Longitudinal slip is constant along a strip.
    let sx = c.ux - y * c.fx;
    let (mut px, mut py) = (D::zero(), D::zero());
    let mut x_prev = half_length;
    // Element centres; the first step from the leading edge is half an element.
    let mut x = half_length - dx * 0.5;
    let (mut sum_px, mut sum_py, mut sum_xpy) = (D::zero(), D::zero(), D::zero());
    for _ in 0..nx {
        let step = x_prev - x;
        // Lateral slip uy + fy x integrated exactly over the step.
        let sy = c.uy + c.fy * (x_prev + x) * 0.5;
        px -= sx * step;
        py -= sy * step;
        // Traction bound of the parabolic pressure; slip where the adhesion traction exceeds it.
        let bound = bound_y - x * x;
        let p2 = px * px + py * py;
        if p2.re() > bound.re() * bound.re() {
            let scale = bound / p2.sqrt();
            px *= scale;
            py *= scale;
        }
        sum_px += px;
        sum_py += py;
        sum_xpy += x * py;
        x_prev = x;
        x -= dx;
    }
    acc[0] += sum_px * area;
    acc[1] += sum_py * area;
    acc[2] += sum_xpy * area;
    acc[3] += y * sum_px * area;
}

/// The strips at +y and −y together: they share the element grid, the lateral slip and the
/// traction bound, and their two independent traction chains interleave (about twice the
/// instruction-level parallelism of one strip at a time). Adds to `acc` like
/// [`integrate_strip`] for both strips.
#[inline]
fn integrate_strip_pair<D: DualNum<Primitive = f64> + Copy>(
    y: D,
    dy: D,
    nx: usize,
    c: &NormalisedCreep<D>,
    acc: &mut [D; 4],
) {
    let bound_y = D::one() - y * y;
    let half_length = bound_y.sqrt();
    let dx = half_length * (2.0 / nx as f64);
    let area = dx * dy;
    let (sx_up, sx_dn) = (c.ux - y * c.fx, c.ux + y * c.fx);
    let (mut pxu, mut pyu, mut pxd, mut pyd) = (D::zero(), D::zero(), D::zero(), D::zero());
    let mut sums = [D::zero(); 6];
    let mut x_prev = half_length;
    let mut x = half_length - dx * 0.5;
    for _ in 0..nx {
        let step = x_prev - x;
        let sy = c.uy + c.fy * (x_prev + x) * 0.5;
        pxu -= sx_up * step;
        pyu -= sy * step;
        pxd -= sx_dn * step;
        pyd -= sy * step;
        let bound = bound_y - x * x;
        let b2 = bound.re() * bound.re();
        let p2u = pxu * pxu + pyu * pyu;
        if p2u.re() > b2 {
            let scale = bound / p2u.sqrt();
            pxu *= scale;
            pyu *= scale;
        }
        let p2d = pxd * pxd + pyd * pyd;
        if p2d.re() > b2 {
            let scale = bound / p2d.sqrt();
            pxd *= scale;
            pyd *= scale;
        }
        sums[0] += pxu;
        sums[1] += pyu;
        sums[2] += x * pyu;
        sums[3] += pxd;
        sums[4] += pyd;
        sums[5] += x * pyd;
        x_prev = x;
        x -= dx;
    }
    acc[0] += (sums[0] + sums[3]) * area;
    acc[1] += (sums[1] + sums[4]) * area;
    acc[2] += (sums[2] + sums[5]) * area;
    acc[3] += y * (sums[0] - sums[3]) * area;
}

/// Normalised FASTSIM on the unit circle (Kalker 1982). Bound |P| ≤ 1 − x'² − y'².
pub fn fastsim_normalised<D: DualNum<Primitive = f64> + Copy>(
    c: &NormalisedCreep<D>,
    grid: &FastsimGrid,
) -> NormalisedForces<D> {
    let mut acc = [D::zero(); 4];
    let nx = grid.nx.max(1);
    let ny = grid.ny.max(1);
    let uniform = |acc: &mut [D; 4]| {
        let dy = 2.0 / ny as f64;
        // Strips at ±y in pairs; the middle one (odd ny) alone.
        for j in 0..ny / 2 {
            let y = 1.0 - dy * (j as f64 + 0.5);
            integrate_strip_pair(D::from(y), D::from(dy), nx, c, acc);
        }
        if ny % 2 == 1 {
            integrate_strip(D::zero(), D::from(dy), nx, c, acc);
        }
    };
    match grid.layout {
        StripLayout::Uniform => uniform(&mut acc),
        StripLayout::Kalker1982 { tol } => {
            let (ux, uy, fx, fy) = (c.ux.re(), c.uy.re(), c.fx.re(), c.fy.re());
            let large_creep = ux.abs() > fx.abs() || uy.abs() > fy.abs();
            let near_singular = fx.abs() < 1e-6 || (ux.abs() - fx.abs()).abs() < 1e-6;
            if large_creep || near_singular {
                // The whole ellipse as one part: the strip-count formula below with the
                // sign-change line at y' = −1 gives ⌊my⌋ + 1 strips. With this count the
                // paper's large-creep case (4) is reproduced; with `my` strips it is not.
                let n = ny + 1;
                let dy = 2.0 / n as f64;
                for j in 0..n {
                    let y = -1.0 + dy * (j as f64 + 0.5);
                    integrate_strip(D::from(y), D::from(dy), nx, c, &mut acc);
                }
            } else {
                // Each half (s = ±1) runs from y' = s to the line y' = ux/fx where the
                // longitudinal slip changes sign.
                for s in [1.0, -1.0] {
                    let ratio = c.ux / c.fx * s;
                    let width = D::one() - ratio;
                    let n = (width.re() * ny as f64 / 2.0).floor() + 1.0;
                    let mut dy = width / n;
                    let y_end = ratio + dy;
                    let mut y = (dy * 0.5 + 1.0) * s;
                    let mut refinements = 0;
                    loop {
                        y -= dy * s;
                        if (y * s).re() >= y_end.re() {
                            integrate_strip(y, dy, nx, c, &mut acc);
                        } else if tol < dy.re() / 2.0 && refinements < 20 {
                            // Halve the strip next to the sign-change line.
                            refinements += 1;
                            dy *= 0.5;
                            y += dy * 0.5 * s;
                            integrate_strip(y, dy, nx, c, &mut acc);
                        } else {
                            integrate_strip(y, dy, nx, c, &mut acc);
                            break;
                        }
                    }
                }
            }
        }
    }
    // ∫(1 − x'² − y'²) dA' = π/2 over the unit circle, hence the factor 2/π.
    let k = 2.0 / PI;
    NormalisedForces {
        tx: acc[0] * k,
        ty: acc[1] * k,
        mx: acc[2] * k,
        my: acc[3] * k,
    }
}

/// [`fastsim_normalised`] evaluated with `DualSVec64<4>` seeded on the real parts of the
/// normalised inputs, its results lifted back to D by the chain rule: exact first
/// derivatives at the cost of 4 directional derivatives, whatever the width of D.
fn fastsim_normalised_chained<D: DualNum<Primitive = f64> + Copy>(
    c: &NormalisedCreep<D>,
    grid: &FastsimGrid,
) -> NormalisedForces<D> {
    let inputs = [c.ux, c.uy, c.fx, c.fy];
    let seeded: [DualSVec64<4>; 4] = std::array::from_fn(|i| {
        DualSVec64::new(
            inputs[i].re(),
            Derivative::derivative_generic(Const::<4>, U1, i),
        )
    });
    let r = fastsim_normalised(
        &NormalisedCreep {
            ux: seeded[0],
            uy: seeded[1],
            fx: seeded[2],
            fy: seeded[3],
        },
        grid,
    );
    let lift = |v: DualSVec64<4>| -> D {
        let g = v.eps.unwrap_generic(Const::<4>, U1);
        let mut out = D::from(v.re);
        for i in 0..4 {
            out += (inputs[i] - inputs[i].re()) * g[i];
        }
        out
    };
    NormalisedForces {
        tx: lift(r.tx),
        ty: lift(r.ty),
        mx: lift(r.mx),
        my: lift(r.my),
    }
}

/// Flexibilities of the simplified theory [m/Pa] matched to linear theory:
/// L1 = 8a/(3GC11), L2 = 8a/(3GC22), L3 = πa√(a/b)/(4GC23) (Kalker 1990, §5.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flexibilities<D> {
    pub l1: D,
    pub l2: D,
    pub l3: D,
}

impl<D: DualNum<Primitive = f64> + Copy> Flexibilities<D> {
    /// From the semi-axes a (rolling), b [m], the shear modulus G [Pa] and Kalker's C.
    pub fn from_kalker(a: D, b: D, shear: f64, c: &KalkerCoefficients<D>) -> Self {
        Self {
            l1: a * (8.0 / (3.0 * shear)) / c.c11,
            l2: a * (8.0 / (3.0 * shear)) / c.c22,
            l3: a * (a / b).sqrt() * (PI / (4.0 * shear)) / c.c23,
        }
    }
}

/// FASTSIM with dimensional inputs: friction limit μN [N], semi-axes a (rolling), b [m],
/// creepages ξx, ξy [-] and spin φ [1/m] in the contact frame; forces on the wheel.
///
/// With p_max = 2N/(πab) the normalised creepages are ux = a ξx/(L1 μ p_max),
/// uy = a ξy/(L2 μ p_max), fx = a b φ/(L3 μ p_max), fy = a² φ/(L3 μ p_max).
pub fn fastsim<D: DualNum<Primitive = f64> + Copy>(
    friction_limit: D,
    a: D,
    b: D,
    xi_x: D,
    xi_y: D,
    phi: D,
    flex: &Flexibilities<D>,
    grid: &FastsimGrid,
) -> CreepForces<D> {
    if friction_limit.re() <= 0.0 || a.re() <= 0.0 || b.re() <= 0.0 {
        return CreepForces::zero();
    }
    // a / (μ p_max) = π a² b / (2 μN).
    let scale = a * a * b * (PI / 2.0) / friction_limit;
    let c = NormalisedCreep {
        ux: scale * xi_x / flex.l1,
        uy: scale * xi_y / flex.l2,
        fx: scale * b * phi / flex.l3,
        fy: scale * a * phi / flex.l3,
    };
    // With dual numbers, run the grid with the 4 derivatives of the normalised inputs only
    // and chain to D's derivatives (first derivatives; f64 takes the direct path).
    let t = if D::NDERIV == 0 {
        fastsim_normalised(&c, grid)
    } else {
        fastsim_normalised_chained(&c, grid)
    };
    CreepForces {
        fx: t.tx * friction_limit,
        fy: t.ty * friction_limit,
        mz: (a * t.mx - b * t.my) * friction_limit,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::kalker::KalkerTable;
    use crate::textdata::Table;
    use std::path::Path;

    const KALKER1982: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../validation/data/kalker/fastsim_kalker1982_reference_cases.csv"
    );

    fn normalised(ux: f64, uy: f64, fx: f64, fy: f64) -> NormalisedCreep<f64> {
        NormalisedCreep { ux, uy, fx, fy }
    }

    #[test]
    fn kalker1982_reference_cases() {
        // The paper's own strip layout and 5 × 5 discretisation. The source compares Tx with
        // its sign flipped ("definition concern"); in our convention the force opposes ux > 0.
        let t = Table::read(Path::new(KALKER1982)).unwrap();
        let col = |n: &str| t.column_named(n).unwrap();
        let (ux, uy, fx, fy) = (col("ux"), col("uy"), col("fx"), col("fy"));
        let (mx, my, tol, tx, ty) = (col("mx"), col("my"), col("tol"), col("Tx"), col("Ty"));
        for i in 0..ux.len() {
            let grid = FastsimGrid {
                nx: mx[i] as usize,
                ny: my[i] as usize,
                layout: StripLayout::Kalker1982 { tol: tol[i] },
            };
            let r = fastsim_normalised(&normalised(ux[i], uy[i], fx[i], fy[i]), &grid);
            // Reference values are printed with 4 decimals.
            assert!(
                (-r.tx - tx[i]).abs() <= 1e-4 && (r.ty - ty[i]).abs() <= 1e-4,
                "case {i}: Tx {} Ty {} vs {} {}",
                -r.tx,
                r.ty,
                tx[i],
                ty[i]
            );
        }
    }

    #[test]
    fn full_slip_tends_to_the_friction_limit() {
        // At large creepage every element slides: |F| → μN (up to the quadrature of the
        // bound over the grid).
        for (ux, uy) in [(1e3, 0.0), (0.0, -1e3), (7e2, 7e2)] {
            let r = fastsim_normalised(&normalised(ux, uy, 0.0, 0.0), &FastsimGrid::default());
            let t = r.tx.hypot(r.ty);
            assert!((t - 1.0).abs() < 0.01, "{ux} {uy}: {t}");
            // Opposes the creepage.
            assert!(r.tx * ux <= 0.0 && r.ty * uy <= 0.0);
        }
    }

    #[test]
    fn uniform_grid_converges() {
        let c = normalised(0.4, -0.3, 0.5, 0.8);
        let fine = fastsim_normalised(&c, &FastsimGrid::uniform(400, 400));
        let err = |n: usize| {
            let r = fastsim_normalised(&c, &FastsimGrid::uniform(n, n));
            (r.tx - fine.tx).hypot(r.ty - fine.ty)
        };
        let (e10, e20, e40) = (err(10), err(20), err(40));
        println!("FASTSIM error vs 400x400: 10x10 {e10:.2e}, 20x20 {e20:.2e}, 40x40 {e40:.2e}");
        assert!(e20 < e10 && e40 < e20, "{e10} {e20} {e40}");
        assert!(e20 < 0.01, "{e20}");
    }

    #[test]
    fn simplified_theory_linear_limit_matches_kalker_linear_forces() {
        // Far from saturation FASTSIM with L1, L2, L3 gives Fx = −f11 ξx,
        // Fy = −f22 ξy − f23 φ (Kalker 1990 §5.2), up to the O(h²) discretisation error.
        let (a, b, g) = (6e-3_f64, 4e-3_f64, 8.08e10_f64);
        let table = KalkerTable::new(0.3);
        let c = table.coefficients::<f64>(a, b);
        let f = table.creep_coefficients::<f64>(a, b, g);
        let flex = Flexibilities::from_kalker(a, b, g, &c);
        let grid = FastsimGrid::uniform(100, 100);
        let mu_n = 1e9_f64; // no saturation
        for (xi_x, xi_y, phi) in [(1e-4, 0.0, 0.0), (0.0, 1e-4, 0.0), (0.0, 0.0, 0.05)] {
            let r = fastsim(mu_n, a, b, xi_x, xi_y, phi, &flex, &grid);
            let fx = -f.f11 * xi_x;
            let fy = -f.f22 * xi_y - f.f23 * phi;
            let scale = fx.abs().max(fy.abs());
            assert!((r.fx - fx).abs() < 2e-3 * scale, "{} vs {fx}", r.fx);
            assert!((r.fy - fy).abs() < 2e-3 * scale, "{} vs {fy}", r.fy);
            // The simplified theory's own moments (integrals of the linear traction):
            // Mz = (3π/32) G C22 a² b ξy (from ξy) and −(32/(15π)) G C23 a^½ b^(7/2) φ (spin).
            let mz = 3.0 * PI / 32.0 * g * c.c22 * a * a * b * xi_y
                - 32.0 / (15.0 * PI) * g * c.c23 * a.sqrt() * b.powf(3.5) * phi;
            assert!(
                (r.mz - mz).abs() <= 2e-3 * mz.abs() + 1e-12,
                "{} vs {mz}",
                r.mz
            );
        }
    }

    #[test]
    fn dual_jacobian_matches_central_differences() {
        use num_dual::{DualSVec64, jacobian};
        let grid = FastsimGrid::uniform(15, 15);
        let x0 = nalgebra::SVector::from([0.4, -0.3, 0.5, 0.8]);
        let f = |v: [f64; 4]| {
            let r = fastsim_normalised(&normalised(v[0], v[1], v[2], v[3]), &grid);
            [r.tx, r.ty, r.mx, r.my]
        };
        let (_, jac) = jacobian(
            |v: nalgebra::SVector<DualSVec64<4>, 4>| {
                let r = fastsim_normalised(
                    &NormalisedCreep {
                        ux: v[0],
                        uy: v[1],
                        fx: v[2],
                        fy: v[3],
                    },
                    &grid,
                );
                nalgebra::SVector::from([r.tx, r.ty, r.mx, r.my])
            },
            &x0,
        );
        for i in 0..4 {
            let h = 1e-7;
            let (mut xp, mut xm) = (<[f64; 4]>::from(x0), <[f64; 4]>::from(x0));
            xp[i] += h;
            xm[i] -= h;
            let (fp, fm) = (f(xp), f(xm));
            for o in 0..4 {
                let fd = (fp[o] - fm[o]) / (2.0 * h);
                assert!(
                    (jac[(o, i)] - fd).abs() < 1e-6,
                    "d{o}/d{i}: {} vs {fd}",
                    jac[(o, i)]
                );
            }
        }
    }

    #[test]
    fn no_load_gives_no_force() {
        let flex = Flexibilities {
            l1: 1e-12,
            l2: 1e-12,
            l3: 1e-12,
        };
        let r = fastsim(
            0.0,
            6e-3,
            4e-3,
            1e-3,
            1e-3,
            0.1,
            &flex,
            &FastsimGrid::default(),
        );
        assert_eq!((r.fx, r.fy, r.mz), (0.0, 0.0, 0.0));
    }
}
