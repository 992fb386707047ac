//! Rigid wheel–rail contact search: a wheelset with its two wheel profiles on a track with its
//! two placed rails, over the wheelset's lateral displacement.
//!
//! For a lateral displacement y (and an optional fixed yaw angle ψ) the search finds the roll
//! angle φ and the centre height z at which both wheels touch their rails, the contact point on
//! each wheel and rail, and the secondary local minimum of the gap (a second contact point, as
//! at tread and flange). It gives geometry only — radii, angles, positions, curvatures — and no
//! forces (mechanics are apart, see [`super`]).
//!
//! Method. Each side is handled in side-local coordinates (η = |y_T| toward the field side,
//! ζ = z_T), in which the right side is the mirror image of the left: the wheelset's shift and
//! roll enter the right side with the opposite sign. A wheel point at lateral coordinate s has
//! axle coordinate a = d + s (d = distance of the taping line from the wheelset centre) and
//! depth b = r0 + f(s) below the axle; rotated by the side roll φₛ and shifted by yₛ it lies at
//! H = yₛ + a·cos φₛ + b·sin φₛ, Z = z + a·sin φₛ − b·cos φₛ (exact rotation). The vertical gap
//! g(s) = Z − R(H) to the rail height R is minimised over s: a coarse scan finds every local
//! minimum, each is refined to g'(s) = 0 (surfaces tangent). Both wheels touch when the two
//! minimum gaps are equal, which fixes φ (Newton, with the derivative from the envelope theorem);
//! z then closes the gaps. Without roll each wheel is lowered independently (the usual
//! simplification for conicity, see `conicity`).
//!
//! Yaw: a yawed wheel of revolution meets a prismatic rail where its envelope in the rail's
//! cross-section does; the profile point at s maps to the envelope point at sin θ = −f'·tan ψ,
//! a = (d + s)·cos ψ + r·sin θ·sin ψ, b = r·cos θ, ahead of the axle by x = r·sin θ·cos ψ −
//! (d + s)·sin ψ (derived from the circle family y = r sin θ sin ψ + a cos ψ, z = −r cos θ; the
//! envelope condition ∂(y, z)/∂(a, θ) = 0 gives sin θ = −r'(a) tan ψ). Curvatures are those of
//! the profile at the contact slice, not corrected for yaw.

use super::grid::GridFunction;
use super::profile::{FitOptions, PlacedRail, RailPlacement, RailProfile, WheelProfile};
use crate::diag::{Error, Location};

/// Index of the left and right side in `[left, right]` arrays.
pub const LEFT: usize = 0;
pub const RIGHT: usize = 1;
/// Human names of the sides.
pub const SIDE_NAMES: [&str; 2] = ["left", "right"];

/// How the rails are positioned laterally.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RailPosition {
    /// Gauge [m] measured between the gauge faces at `depth` [m] below the top of the rails
    /// (EN 13848-1: 14 mm).
    Gauge { gauge: f64, depth: f64 },
    /// The rail files are given in the frame of their centred wheel (EN 15302 Annex D).
    WheelFrame,
}

/// Everything that defines a wheelset on a track for the contact search.
#[derive(Debug, Clone)]
pub struct ContactSetup {
    /// Wheel profiles `[left, right]`.
    pub wheels: [WheelProfile; 2],
    /// Nominal rolling radius at the taping line `[left, right]` [m].
    pub radius: [f64; 2],
    /// Distance between the flange backs (inner faces) of the two wheels [m].
    pub flange_back_spacing: f64,
    /// Rail profiles `[left, right]`.
    pub rails: [RailProfile; 2],
    /// Rail inclination toward the track centre [rad] (1:20 → atan(1/20)).
    pub inclination: f64,
    pub rail_position: RailPosition,
    /// Let the wheelset roll so that both wheels touch (true), or lower each wheel on its own.
    pub roll: bool,
    /// Fixed yaw angle of the wheelset [rad].
    pub yaw: f64,
    /// A secondary contact closer than this (vertical gap) [m] counts as two-point contact.
    pub two_point_gap: f64,
    pub rail_fit: FitOptions,
}

/// Default threshold for two-point contact: 0.05 mm, the order of the static Hertz approach of
/// a wheel (67 µm for the Corail wheel of the Hertz worked example, `docs/sources.md`
/// \[Johnson 1985\]), so a secondary
/// point within it would be loaded in an elastic contact.
pub const DEFAULT_TWO_POINT_GAP: f64 = 5e-5;

impl ContactSetup {
    /// The pair of Touati et al. 2018 (Tables 1–2): S1002 wheels of rolling radius
    /// 0.445 m with flange backs 1360 mm apart, on 54E1 rails inclined 1:20, gauge 1435 mm.
    pub fn s1002_on_54e1_1in20() -> Self {
        Self::symmetric(
            WheelProfile::s1002(),
            RailProfile::rail_54e1(),
            (1.0_f64 / 20.0).atan(),
            1.435,
            1.360,
            0.445,
        )
    }

    /// The same wheel and rail on both sides, rails placed by gauge at 14 mm depth, with roll.
    pub fn symmetric(
        wheel: WheelProfile,
        rail: RailProfile,
        inclination: f64,
        gauge: f64,
        flange_back_spacing: f64,
        radius: f64,
    ) -> Self {
        Self {
            wheels: [wheel.clone(), wheel],
            radius: [radius; 2],
            flange_back_spacing,
            rails: [rail.clone(), rail],
            inclination,
            rail_position: RailPosition::Gauge {
                gauge,
                depth: 0.014,
            },
            roll: true,
            yaw: 0.0,
            two_point_gap: DEFAULT_TWO_POINT_GAP,
            rail_fit: FitOptions::rail(),
        }
    }
}

/// The contact at one wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelContact {
    /// Contact position on the wheel profile: s from the taping line, > 0 toward the field side [m].
    pub wheel_s: f64,
    /// Contact position on the rail profile, in the rail's own frame, > 0 toward the field side [m].
    pub rail_v: f64,
    /// Rolling radius [m].
    pub radius: f64,
    /// Contact angle [rad]: slope angle of the common tangent in the track frame, positive when
    /// the surface rises toward the flange (see NOTATION.md).
    pub gamma: f64,
    /// Contact point in the track frame: lateral y_T and height z_T [m].
    pub y_track: f64,
    pub z_track: f64,
    /// Longitudinal position of the contact relative to the wheelset centre [m] (0 without yaw).
    pub x_track: f64,
    /// Lateral curvature of the wheel profile at the contact [1/m], positive convex.
    pub curvature_wheel: f64,
    /// Lateral curvature of the rail profile at the contact [1/m], positive convex.
    pub curvature_rail: f64,
    /// Curvature of the wheel in the rolling direction, cos δ / r [1/m] (δ = profile slope angle).
    pub curvature_rolling: f64,
    /// The second-lowest local minimum of the gap, if any.
    pub secondary: Option<SecondaryContact>,
}

/// A secondary (not touching, or barely) contact point on the same wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondaryContact {
    /// Vertical gap at the secondary point while the primary touches [m].
    pub gap: f64,
    pub wheel_s: f64,
    pub rail_v: f64,
    pub radius: f64,
    pub gamma: f64,
}

/// The wheelset resting on the rails at one lateral displacement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactState {
    /// Lateral displacement of the wheelset centre [m], > 0 toward the left rail.
    pub y: f64,
    /// Roll angle [rad], positive anticlockwise about x (left wheel up).
    pub roll: f64,
    /// Height of the wheelset centre above the top of the rails [m].
    pub z: f64,
    /// Contacts `[left, right]`.
    pub wheels: [WheelContact; 2],
}

impl ContactState {
    /// Rolling-radius difference r_left − r_right [m].
    pub fn delta_r(&self) -> f64 {
        self.wheels[LEFT].radius - self.wheels[RIGHT].radius
    }
}

/// A wheel curve in side-local wheelset coordinates: axle coordinate a(s) and depth b(s).
#[derive(Debug, Clone)]
struct WheelCurve {
    f: GridFunction,
    d: f64,
    r0: f64,
    cos_psi: f64,
    sin_psi: f64,
    tan_psi: f64,
}

impl WheelCurve {
    /// (a, b) at s.
    #[inline]
    fn point(&self, s: f64) -> (f64, f64) {
        if self.tan_psi == 0.0 {
            return (self.d + s, self.r0 + self.f.value(s));
        }
        let [f, f1, _] = self.f.eval(s);
        let r = self.r0 + f;
        let st = -f1 * self.tan_psi;
        let ct = (1.0 - st * st).max(0.0).sqrt();
        ((self.d + s) * self.cos_psi + r * st * self.sin_psi, r * ct)
    }

    /// (a, b, a', b') at s.
    #[inline]
    fn point_d(&self, s: f64) -> [f64; 4] {
        let [f, f1, f2] = self.f.eval(s);
        let r = self.r0 + f;
        if self.tan_psi == 0.0 {
            return [self.d + s, r, 1.0, f1];
        }
        let st = -f1 * self.tan_psi;
        let ct = (1.0 - st * st).max(1e-12).sqrt();
        let dst = -f2 * self.tan_psi;
        let dct = -st * dst / ct;
        [
            (self.d + s) * self.cos_psi + r * st * self.sin_psi,
            r * ct,
            self.cos_psi + (f1 * st + r * dst) * self.sin_psi,
            f1 * ct + r * dct,
        ]
    }

    /// (a, b) at node `i` of the wheel grid (exact node values, no interpolation).
    #[inline]
    fn point_at_node(&self, i: usize) -> (f64, f64) {
        let s = self.f.node_x(i);
        let [f, f1, _] = self.f.node(i);
        let r = self.r0 + f;
        if self.tan_psi == 0.0 {
            return (self.d + s, r);
        }
        let st = -f1 * self.tan_psi;
        let ct = (1.0 - st * st).max(0.0).sqrt();
        ((self.d + s) * self.cos_psi + r * st * self.sin_psi, r * ct)
    }

    /// Longitudinal offset of the envelope point ahead of the wheelset centre (side-local).
    fn lead(&self, s: f64) -> f64 {
        if self.tan_psi == 0.0 {
            return 0.0;
        }
        let [f, f1, _] = self.f.eval(s);
        let r = self.r0 + f;
        r * (-f1 * self.tan_psi) * self.cos_psi - (self.d + s) * self.sin_psi
    }
}

/// Side-local pose: shift, cos and sin of the roll.
#[derive(Debug, Clone, Copy)]
struct Pose {
    sh: f64,
    c: f64,
    sn: f64,
}

impl Pose {
    fn new(sh: f64, roll: f64) -> Self {
        let (sn, c) = roll.sin_cos();
        Self { sh, c, sn }
    }
}

/// One side's compiled geometry.
#[derive(Debug, Clone)]
struct SideGeometry {
    wheel: WheelCurve,
    rail: PlacedRail,
    /// +1 left, −1 right: side-local = sign × track lateral.
    sign: f64,
    name: &'static str,
    wheel_name: String,
}

/// A local minimum of the gap over s.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    s: f64,
    g: f64,
    /// The minimum lies at the end of the profile data, not at a tangency.
    edge: bool,
}

impl SideGeometry {
    /// Gap without the centre height z; +∞ where the wheel point is beyond the rail's band.
    #[inline]
    fn gap(&self, p: &Pose, s: f64) -> f64 {
        let (a, b) = self.wheel.point(s);
        let h = p.sh + p.c * a + p.sn * b;
        if !self.rail.height.contains(h) {
            return f64::INFINITY;
        }
        p.sn * a - p.c * b - self.rail.height.value(h)
    }

    /// Gap and its slope dg/ds.
    #[inline]
    fn gap_slope(&self, p: &Pose, s: f64) -> (f64, f64) {
        let [a, b, da, db] = self.wheel.point_d(s);
        let h = p.sh + p.c * a + p.sn * b;
        let [r, r1, _] = self.rail.height.eval(h);
        let g = p.sn * a - p.c * b - r;
        let dz = p.sn * da - p.c * db;
        let dh = p.c * da + p.sn * db;
        (g, dz - r1 * dh)
    }

    /// ∂g/∂φₛ at fixed s (envelope theorem: the derivative of the minimum gap).
    fn gap_droll(&self, p: &Pose, s: f64) -> f64 {
        let (a, b) = self.wheel.point(s);
        let h = p.sh + p.c * a + p.sn * b;
        let r1 = self.rail.height.eval(h)[1];
        (p.c * a + p.sn * b) - r1 * (-p.sn * a + p.c * b)
    }

    fn s_range(&self) -> (f64, f64) {
        (self.wheel.f.x_min(), self.wheel.f.x_max())
    }

    /// All local minima of the gap on a coarse scan (every other wheel node, over the nodes
    /// that lie above the rail's band), refined.
    fn scan(&self, p: &Pose, step: f64, out: &mut Vec<Candidate>) {
        out.clear();
        let f = &self.wheel.f;
        let n = f.len();
        let stride = ((step / f.dx()).round() as usize).max(1);
        let rail = &self.rail.height;
        let h_at = |i: usize| {
            let (a, b) = self.wheel.point_at_node(i);
            p.sh + p.c * a + p.sn * b
        };
        // H increases with s: the nodes above the rail band form one run
        let lower_bound = |pred: &dyn Fn(usize) -> bool| {
            let (mut lo, mut hi) = (0usize, n);
            while lo < hi {
                let mid = usize::midpoint(lo, hi);
                if pred(mid) {
                    lo = mid + 1;
                } else {
                    hi = mid;
                }
            }
            lo
        };
        let i_lo = lower_bound(&|i| h_at(i) < rail.x_min());
        let i_end = lower_bound(&|i| h_at(i) <= rail.x_max());
        if i_end <= i_lo {
            return;
        }
        let i_hi = i_end - 1;
        let gap_at = |i: usize| {
            let (a, b) = self.wheel.point_at_node(i);
            let h = p.sh + p.c * a + p.sn * b;
            p.sn * a - p.c * b - rail.value(h)
        };
        // sample indices: i_lo, i_lo + stride, …, and always i_hi
        let count = (i_hi - i_lo) / stride + 1 + usize::from((i_hi - i_lo) % stride != 0);
        let idx = |k: usize| (i_lo + k * stride).min(i_hi);
        let mut g_prev2 = f64::INFINITY;
        let mut g_prev = f64::INFINITY;
        for k in 0..=count {
            let g = if k < count {
                gap_at(idx(k))
            } else {
                f64::INFINITY
            };
            // sample k−1 is a local minimum of the samples
            if k >= 1 && g_prev <= g && g_prev < g_prev2 {
                let km = k - 1;
                let edge_lo = km == 0;
                let edge_hi = km + 1 == count;
                let s_at = |j: usize| f.node_x(idx(j));
                let a = if edge_lo { s_at(km) } else { s_at(km - 1) };
                let b = if edge_hi { s_at(km) } else { s_at(km + 1) };
                out.push(self.refine(p, a, b, s_at(km), g_prev, edge_lo, edge_hi));
            }
            g_prev2 = g_prev;
            g_prev = g;
        }
    }

    /// Refine a minimum bracketed by [a, b] (either end may be the end of the data).
    #[allow(clippy::fn_params_excessive_bools)]
    fn refine(
        &self,
        p: &Pose,
        a: f64,
        b: f64,
        s0: f64,
        g0: f64,
        edge_lo: bool,
        edge_hi: bool,
    ) -> Candidate {
        let (ga, da) = self.gap_slope(p, a);
        let (gb, db) = self.gap_slope(p, b);
        if da < 0.0 && db > 0.0 && ga.is_finite() && gb.is_finite() {
            let s = self.root_of_slope(p, a, b, da, db);
            let g = self.gap(p, s);
            if g.is_finite() {
                return Candidate { s, g, edge: false };
            }
        }
        // no tangency inside: the minimum sits at an end of the data
        let (s, g) = if edge_lo && ga.is_finite() && da >= 0.0 {
            (a, ga)
        } else if edge_hi && gb.is_finite() && db <= 0.0 {
            (b, gb)
        } else {
            (s0, g0)
        };
        Candidate {
            s,
            g,
            edge: edge_lo || edge_hi,
        }
    }

    /// Root of dg/ds in [a, b] with da < 0 < db (Illinois false position).
    fn root_of_slope(&self, p: &Pose, mut a: f64, mut b: f64, mut da: f64, mut db: f64) -> f64 {
        let mut side = 0i8;
        let mut s = a;
        for _ in 0..60 {
            s = (a * db - b * da) / (db - da);
            if !(s > a && s < b) {
                s = 0.5 * (a + b);
            }
            let d = self.gap_slope(p, s).1;
            if d == 0.0 || (b - a) < 1e-11 {
                break;
            }
            if d < 0.0 {
                a = s;
                da = d;
                if side == -1 {
                    db *= 0.5;
                }
                side = -1;
            } else {
                b = s;
                db = d;
                if side == 1 {
                    da *= 0.5;
                }
                side = 1;
            }
            if (b - a).abs() < 1e-12 {
                break;
            }
        }
        s
    }

    /// Re-find a candidate after the pose changed a little: refine around its last position.
    fn track(&self, p: &Pose, c: &Candidate, step: f64) -> Candidate {
        let (lo, hi) = self.s_range();
        if c.edge {
            return Candidate {
                s: c.s,
                g: self.gap(p, c.s),
                edge: true,
            };
        }
        let mut w = step;
        for _ in 0..8 {
            let a = (c.s - w).max(lo);
            let b = (c.s + w).min(hi);
            let (ga, da) = self.gap_slope(p, a);
            let (gb, db) = self.gap_slope(p, b);
            if ga.is_finite() && gb.is_finite() && da < 0.0 && db > 0.0 {
                let s = self.root_of_slope(p, a, b, da, db);
                return Candidate {
                    s,
                    g: self.gap(p, s),
                    edge: false,
                };
            }
            w *= 2.0;
        }
        // lost it: fall back to the gap at the old position (the caller rescans)
        Candidate {
            s: c.s,
            g: self.gap(p, c.s),
            edge: c.edge,
        }
    }

    /// The full contact description at the primary candidate.
    fn contact(&self, p: &Pose, c: &Candidate, second: Option<&Candidate>) -> WheelContact {
        let at = |s: f64| {
            let [a, b, _, _] = self.wheel.point_d(s);
            let h = p.sh + p.c * a + p.sn * b;
            let [r, r1, r2] = self.rail.height.eval(h);
            (h, r, r1, r2)
        };
        let (h, zr, r1, r2) = at(c.s);
        let [f, f1, f2] = self.wheel.f.eval(c.s);
        let radius = self.wheel.r0 + f;
        let secondary = second.map(|c2| {
            let (h2, zr2, r1b, _) = at(c2.s);
            SecondaryContact {
                gap: (c2.g - c.g).max(0.0),
                wheel_s: c2.s,
                rail_v: self.rail.to_profile_frame(h2, zr2)[0],
                radius: self.wheel.r0 + self.wheel.f.value(c2.s),
                gamma: r1b.atan(),
            }
        });
        WheelContact {
            wheel_s: c.s,
            rail_v: self.rail.to_profile_frame(h, zr)[0],
            radius,
            gamma: r1.atan(),
            y_track: self.sign * h,
            z_track: zr,
            x_track: self.sign * self.wheel.lead(c.s),
            curvature_wheel: -f2 / (1.0 + f1 * f1).powf(1.5),
            curvature_rail: -r2 / (1.0 + r1 * r1).powf(1.5),
            curvature_rolling: 1.0 / (radius * (1.0 + f1 * f1).sqrt()),
            secondary,
        }
    }
}

/// The compiled contact geometry of a wheelset on a track (immutable; one per setup).
#[derive(Debug, Clone)]
pub struct ContactGeometry {
    sides: [SideGeometry; 2],
    roll: bool,
    two_point_gap: f64,
    scan_step: f64,
    /// Lateral position of each taping line from the wheelset centre [m] `[left, right]`.
    pub taping_line: [f64; 2],
    /// The rails as placed `[left, right]` (side-local coordinates).
    pub rails: [PlacedRail; 2],
    /// The setup it was built from.
    pub setup: ContactSetup,
}

/// Work space reused between positions (no allocation per position).
#[derive(Debug, Default, Clone)]
pub struct SearchState {
    roll: f64,
    started: bool,
    cand: [Vec<Candidate>; 2],
}

impl ContactGeometry {
    /// Place the rails and wheels; errors name the profile that does not fit.
    pub fn new(setup: &ContactSetup) -> Result<Self, Error> {
        let mut taping_line = [0.0; 2];
        let mut rails = Vec::with_capacity(2);
        let mut sides = Vec::with_capacity(2);
        for side in [LEFT, RIGHT] {
            let w = &setup.wheels[side];
            // taping line from the wheelset centre: half the flange-back spacing plus the
            // flange back's distance from the taping line
            let d = 0.5 * setup.flange_back_spacing - w.flange_back;
            taping_line[side] = d;
            let placement = match setup.rail_position {
                RailPosition::Gauge { gauge, depth } => RailPlacement::Gauge {
                    half_gauge: 0.5 * gauge,
                    depth,
                },
                RailPosition::WheelFrame => RailPlacement::WheelFrame { taping_line: d },
            };
            let rail = setup.rails[side]
                .place(setup.inclination, placement, &setup.rail_fit)
                .map_err(|e| prefix_error(e, SIDE_NAMES[side]))?;
            let (sp, cp) = setup.yaw.sin_cos();
            let wheel = WheelCurve {
                f: w.radius_increase.clone(),
                d,
                r0: setup.radius[side],
                cos_psi: cp,
                sin_psi: sp,
                tan_psi: setup.yaw.tan(),
            };
            rails.push(rail.clone());
            sides.push(SideGeometry {
                wheel,
                rail,
                sign: if side == LEFT { 1.0 } else { -1.0 },
                name: SIDE_NAMES[side],
                wheel_name: w.name.clone(),
            });
        }
        for (k, r) in setup.radius.iter().enumerate() {
            if !(r.is_finite() && *r > 0.05 && *r < 2.0) {
                return Err(Error::input(
                    Location::None,
                    format!(
                        "{} wheel: nominal rolling radius {r} m is not plausible (expected 0.05–2 m; note the radius is in metres)",
                        SIDE_NAMES[k]
                    ),
                ));
            }
        }
        let scan_step = 2.0
            * setup.wheels[0]
                .radius_increase
                .dx()
                .min(setup.wheels[1].radius_increase.dx());
        let [sl, sr]: [SideGeometry; 2] = sides.try_into().expect("two sides");
        let [rl, rr]: [PlacedRail; 2] = rails.try_into().expect("two rails");
        Ok(Self {
            sides: [sl, sr],
            roll: setup.roll,
            two_point_gap: setup.two_point_gap,
            scan_step,
            taping_line,
            rails: [rl, rr],
            setup: setup.clone(),
        })
    }

    /// Threshold for the two-point flag [m].
    pub fn two_point_gap(&self) -> f64 {
        self.two_point_gap
    }

    /// Solve one position from scratch.
    pub fn solve(&self, y: f64) -> Result<ContactState, Error> {
        self.solve_with(y, &mut SearchState::default())
    }

    /// Solve one position, warm-started from (and updating) `state`.
    pub fn solve_with(&self, y: f64, state: &mut SearchState) -> Result<ContactState, Error> {
        let step = self.scan_step;
        let mut roll = if self.roll && state.started {
            state.roll
        } else {
            0.0
        };
        let poses = |roll: f64| {
            [
                Pose::new(self.sides[LEFT].sign * y, self.sides[LEFT].sign * roll),
                Pose::new(self.sides[RIGHT].sign * y, self.sides[RIGHT].sign * roll),
            ]
        };
        let mut p = poses(roll);
        for (k, pk) in p.iter().enumerate() {
            let mut c = std::mem::take(&mut state.cand[k]);
            self.sides[k].scan(pk, step, &mut c);
            if c.is_empty() {
                return Err(self.never_touch(k, y));
            }
            state.cand[k] = c;
        }
        if self.roll {
            let roll0 = roll;
            roll = self.solve_roll(y, roll, state)?;
            p = poses(roll);
            if (roll - roll0).abs() > 1e-3 {
                // the roll changed a lot: look for minima that were not there before
                for (k, pk) in p.iter().enumerate() {
                    let mut c = std::mem::take(&mut state.cand[k]);
                    self.sides[k].scan(pk, step, &mut c);
                    state.cand[k] = c;
                }
                roll = self.solve_roll(y, roll, state)?;
                p = poses(roll);
            }
        }
        // primary and secondary minimum on each side
        let mut wheels = [None, None];
        let mut h = [0.0; 2];
        for k in 0..2 {
            let c = &mut state.cand[k];
            c.sort_by(|a, b| a.g.total_cmp(&b.g));
            dedup_candidates(c);
            let first = c[0];
            if first.edge {
                return Err(self.edge_contact(k, y, first.s));
            }
            h[k] = first.g;
            let second = c.iter().skip(1).find(|c2| !c2.edge);
            wheels[k] = Some((first, second.copied()));
        }
        // centre height: both wheels touch (with roll the two gaps are equal; without roll
        // each wheel is lowered on its own and z is their mean)
        let z = -0.5 * (h[0] + h[1]);
        let mut out = [None, None];
        for (k, o) in out.iter_mut().enumerate() {
            let (first, second) = wheels[k].expect("set above");
            *o = Some(self.sides[k].contact(&p[k], &first, second.as_ref()));
        }
        state.roll = roll;
        state.started = true;
        Ok(ContactState {
            y,
            roll,
            z,
            wheels: [out[0].expect("left"), out[1].expect("right")],
        })
    }

    /// Newton on F(φ) = h_L(φ) − h_R(φ) = 0, safeguarded by bisection once bracketed.
    fn solve_roll(&self, y: f64, roll0: f64, state: &mut SearchState) -> Result<f64, Error> {
        let step = self.scan_step;
        let eval = |roll: f64, state: &mut SearchState| -> (f64, f64) {
            let mut hmin = [0.0; 2];
            let mut dh = [0.0; 2];
            for k in 0..2 {
                let side = &self.sides[k];
                let p = Pose::new(side.sign * y, side.sign * roll);
                for c in &mut state.cand[k] {
                    *c = side.track(&p, c, step);
                }
                // candidates that left the rail's band are gone; if none is left, look again
                state.cand[k].retain(|c| c.g.is_finite());
                if state.cand[k].is_empty() {
                    let mut c = std::mem::take(&mut state.cand[k]);
                    side.scan(&p, step, &mut c);
                    state.cand[k] = c;
                }
                let (best, best_s) = state.cand[k].iter().fold((f64::INFINITY, 0.0), |b, c| {
                    if c.g < b.0 { (c.g, c.s) } else { b }
                });
                hmin[k] = best;
                // dh/dφ = sign · ∂g/∂φₛ
                dh[k] = side.sign * side.gap_droll(&p, best_s);
            }
            (hmin[0] - hmin[1], dh[0] - dh[1])
        };
        let mut roll = roll0;
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        let mut last_good: Option<f64> = None;
        for _ in 0..80 {
            let (f, df) = eval(roll, state);
            if !f.is_finite() {
                // a wheel left its rail's band: step back toward the last good roll angle
                match last_good {
                    Some(g) if (roll - g).abs() > 1e-15 => {
                        if roll > g {
                            hi = hi.min(roll);
                        } else {
                            lo = lo.max(roll);
                        }
                        roll = 0.5 * (roll + g);
                        continue;
                    }
                    _ => {
                        return Err(Error::Numerical(format!(
                            "contact search: the wheels lose the rails at y = {:.3} mm (roll {roll:.3e} rad)",
                            y * 1e3
                        )));
                    }
                }
            }
            last_good = Some(roll);
            if f.abs() < 1e-13 {
                return Ok(roll);
            }
            // F grows with the roll (raising the left wheel opens its gap)
            if f > 0.0 {
                hi = hi.min(roll);
            } else {
                lo = lo.max(roll);
            }
            let bracketed = lo.is_finite() && hi.is_finite();
            if bracketed && (hi - lo) < 1e-15 {
                return Ok(0.5 * (lo + hi));
            }
            // Newton step, at most 5 mrad (the minimum gap has kinks where the contact point
            // switches), bisection once bracketed if Newton leaves the bracket
            let mut next = if df > 0.0 {
                roll - (f / df).clamp(-5e-3, 5e-3)
            } else {
                f64::NAN
            };
            if !next.is_finite() || (bracketed && !(next > lo && next < hi)) {
                next = if bracketed {
                    0.5 * (lo + hi)
                } else if f > 0.0 {
                    roll - 5e-3
                } else {
                    roll + 5e-3
                };
            }
            roll = next.clamp(-0.5, 0.5);
        }
        Err(Error::Numerical(format!(
            "contact search: no roll angle found at which both wheels touch at y = {:.3} mm",
            y * 1e3
        )))
    }

    fn never_touch(&self, k: usize, y: f64) -> Error {
        let s = &self.sides[k];
        Error::input(
            Location::None,
            format!(
                "the {} wheel ({}) and rail ({}) never touch at y = {:.2} mm: the wheel's running surface lies beyond the rail head (check the gauge, flange-back spacing and the profile frames)",
                s.name,
                s.wheel_name,
                s.rail.name,
                y * 1e3
            ),
        )
    }

    fn edge_contact(&self, k: usize, y: f64, s_at: f64) -> Error {
        let s = &self.sides[k];
        Error::input(
            Location::None,
            format!(
                "at y = {:.2} mm the {} wheel ({}) would touch the rail ({}) at the end of the profile data (wheel s = {:.2} mm), not at a tangent point: the profiles do not cover this position; reduce the lateral range or extend the profiles",
                y * 1e3,
                s.name,
                s.wheel_name,
                s.rail.name,
                s_at * 1e3
            ),
        )
    }
}

/// Drop candidates that converged to the same minimum (within 0.1 mm), keeping the lower one;
/// the slice must be sorted by gap.
fn dedup_candidates(c: &mut Vec<Candidate>) {
    let mut i = 1;
    while i < c.len() {
        if c[..i].iter().any(|k| (k.s - c[i].s).abs() < 1e-4) {
            c.remove(i);
        } else {
            i += 1;
        }
    }
}

fn prefix_error(e: Error, side: &str) -> Error {
    match e {
        Error::Input(mut d) => {
            if matches!(d.location, Location::None) {
                d.message = format!("{side} rail: {}", d.message);
            }
            Error::Input(d)
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s1002_54e1(roll: bool) -> ContactGeometry {
        let mut setup = ContactSetup::s1002_on_54e1_1in20();
        setup.roll = roll;
        ContactGeometry::new(&setup).unwrap()
    }

    #[test]
    fn centred_symmetric_wheelset_has_symmetric_contact() {
        let g = s1002_54e1(true);
        let c = g.solve(0.0).unwrap();
        assert!(c.roll.abs() < 1e-12, "{}", c.roll);
        assert!(c.delta_r().abs() < 1e-12);
        let (l, r) = (c.wheels[LEFT], c.wheels[RIGHT]);
        assert!((l.wheel_s - r.wheel_s).abs() < 1e-9);
        assert!((l.y_track + r.y_track).abs() < 1e-9);
        // at 1:20 the contact sits ≈ 12 mm outside the taping line (S1002 on 54E1, computed;
        // docs/sources.md [Touati 2018], [EN 13715])
        assert!(l.wheel_s > 0.010 && l.wheel_s < 0.015, "s = {}", l.wheel_s);
        // tangency: contact angle equals the wheel slope there (no roll)
        let f1 = WheelProfile::s1002().radius_increase.eval(l.wheel_s)[1];
        assert!(
            (l.gamma.tan() + f1).abs() < 1e-9,
            "{} vs {}",
            l.gamma.tan(),
            -f1
        );
    }

    #[test]
    fn displacement_to_the_left_enlarges_the_left_radius() {
        let g = s1002_54e1(true);
        let c = g.solve(0.004).unwrap();
        assert!(c.delta_r() > 0.0);
        assert!(c.roll > 0.0, "left wheel rides up: {}", c.roll);
        // the two wheels touch: both gaps closed at the common z
        let m = g.solve(-0.004).unwrap();
        assert!((m.delta_r() + c.delta_r()).abs() < 1e-9, "antisymmetry");
        assert!((m.roll + c.roll).abs() < 1e-12);
        assert!((m.z - c.z).abs() < 1e-12);
    }

    #[test]
    fn yawed_wheelset_contact_leads_by_r_tan_gamma_psi() {
        // a yawed wheel of revolution touches a prismatic rail ahead of (or behind) its lowest
        // point by r·tanγ·tanψ (the envelope condition sin θ = tanγ_W·tanψ); the lead has
        // opposite signs on the two wheels, and Δr changes only to second order in ψ
        let mut setup = ContactSetup::symmetric(
            WheelProfile::s1002(),
            RailProfile::rail_54e1(),
            (1.0_f64 / 40.0).atan(),
            1.435,
            1.360,
            0.46,
        );
        let straight = ContactGeometry::new(&setup).unwrap().solve(0.002).unwrap();
        let psi = 0.01;
        setup.yaw = psi;
        let g = ContactGeometry::new(&setup).unwrap();
        let c = g.solve(0.002).unwrap();
        for k in [LEFT, RIGHT] {
            let w = c.wheels[k];
            let d = g.taping_line[k];
            let centre_x = -g.sides[k].sign * (d + w.wheel_s) * psi.sin();
            let slope = g.setup.wheels[k].radius_increase.eval(w.wheel_s)[1];
            let lead = w.x_track - centre_x;
            let expect = -g.sides[k].sign * w.radius * slope * psi.tan() * psi.cos();
            assert!((lead - expect).abs() < 1e-9, "{k}: {lead} vs {expect}");
            assert!(lead.abs() > 0.4 * w.radius * slope.abs() * psi);
        }
        assert!(c.wheels[LEFT].x_track * c.wheels[RIGHT].x_track < 0.0);
        let rel = (c.delta_r() - straight.delta_r()).abs() / straight.delta_r().abs();
        assert!(rel < 0.05, "Δr changed by {rel}");
    }

    #[test]
    fn flange_contact_at_large_displacement() {
        let g = s1002_54e1(true);
        // 6.4 mm: on the 70° flank of S1002 (section E, slope 2.747)
        let c = g.solve(0.0064).unwrap();
        let l = c.wheels[LEFT];
        assert!(
            (l.gamma.to_degrees() - 70.0).abs() < 0.5,
            "flange contact angle {}",
            l.gamma.to_degrees()
        );
        assert!(l.wheel_s < -0.038 && l.wheel_s > -0.040, "{}", l.wheel_s);
    }
}
