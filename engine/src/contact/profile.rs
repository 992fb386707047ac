//! Wheel and rail cross-section profiles: the analytic S1002 wheel (EN 13715), the 54E1 and
//! 60E1 rail heads from their arc construction (EN 13674-1), profiles given as measured or
//! exchanged points, and the placement of a rail in the track (inclination, gauge).
//!
//! Every profile ends up as a [`GridFunction`] over its lateral coordinate, with value, slope and
//! second derivative at each node: exact for the analytic profiles, from a local weighted cubic
//! fit along the arc length for point data (which smooths measurement noise and gives stable
//! slopes and curvatures). Only the *running band* is kept — the part reachable from the taping
//! line (wheel) or the top (rail) without exceeding a maximum surface angle; vertical or
//! undercut faces (flange back, field face, rail gauge face below the head) are dropped.
//!
//! Frames (see `NOTATION.md`, contact geometry):
//! - wheel: `s` = lateral coordinate from the taping line, **s > 0 toward the field side**
//!   (s < 0 toward the flange); `f(s)` = rolling-radius increase over the taping-line radius.
//! - rail: `v` = lateral coordinate in the rail's own profile frame, **v > 0 toward the field
//!   side** (v < 0 toward the gauge face), `z` up; for the generated rails the origin is the
//!   crown apex of the uncanted rail.
//! - placed rail: side-local track coordinates `η` = |y_T| (distance from the track centre
//!   line, growing toward the field side) and `ζ` = z_T.
//!
//! This module does not search contact points (see `geometry`) and reads no files (see
//! `profile_io`). All lengths are metres.

use std::path::PathBuf;

use super::grid::GridFunction;
use crate::diag::{Error, Location};

/// Steepest surface angle kept in the running band by default: 85°. S1002's flange flank is
/// 70° (EN 13715, section E slope 2.747); rigid contact steeper than 85° does not occur before
/// the flange climbs.
pub const DEFAULT_MAX_ANGLE_DEG: f64 = 85.0;

/// How a profile is resampled into a [`GridFunction`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Node spacing of the resampled function [m].
    pub spacing: f64,
    /// Half-width (along the arc length) of the local smoothing window for point data [m].
    pub window: f64,
    /// Steepest surface angle kept in the running band [rad].
    pub max_angle: f64,
}

impl FitOptions {
    /// Wheels: 0.1 mm nodes, 1 mm smoothing half-width.
    pub fn wheel() -> Self {
        Self {
            spacing: 1e-4,
            window: 1e-3,
            max_angle: DEFAULT_MAX_ANGLE_DEG.to_radians(),
        }
    }
    /// Rails: 0.05 mm nodes (rail heads are narrower and more curved), 1 mm smoothing.
    pub fn rail() -> Self {
        Self {
            spacing: 5e-5,
            window: 1e-3,
            max_angle: DEFAULT_MAX_ANGLE_DEG.to_radians(),
        }
    }
}

/// Profile points read from a file, already in the canonical orientation of the profile kind
/// (wheel: `[s, f]`; rail: `[v, z]`), in metres, each with its one-based source line.
#[derive(Debug, Clone)]
pub struct ProfilePoints {
    pub path: PathBuf,
    pub points: Vec<[f64; 2]>,
    pub lines: Vec<usize>,
}

impl ProfilePoints {
    fn location(&self, k: usize) -> Location {
        match self.lines.get(k) {
            Some(&l) if l > 0 => Location::line(&self.path, l),
            _ => Location::file(&self.path),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Wheels

/// A wheel profile: rolling-radius increase over the lateral coordinate from the taping line.
#[derive(Debug, Clone)]
pub struct WheelProfile {
    pub name: String,
    /// f(s) [m] over s [m] (s > 0 toward the field side), running band only.
    pub radius_increase: GridFunction,
    /// Lateral coordinate of the flange back (inner face) [m]: −70 mm for EN 13715 profiles.
    pub flange_back: f64,
    /// Profile points `[s, f]` [m] for drawing, including the parts not used for contact.
    pub outline: Vec<[f64; 2]>,
}

/// EN 13715 places the taping line 70 mm from the flange back (data/profiles README).
pub const EN13715_FLANGE_BACK: f64 = -0.070;

impl WheelProfile {
    /// Build from an analytic `f(s) -> [f, f', f'']` defined on `[lo, hi]` (must contain s = 0).
    pub fn from_function(
        name: impl Into<String>,
        lo: f64,
        hi: f64,
        flange_back: f64,
        fit: &FitOptions,
        f: impl Fn(f64) -> [f64; 3],
    ) -> Self {
        let max_slope = fit.max_angle.tan();
        // running band: walk from the taping line until the profile gets too steep
        let step = fit.spacing / 4.0;
        let steep = |s: f64| f(s)[1].abs() > max_slope;
        let mut b_lo = 0.0_f64.clamp(lo, hi);
        while b_lo - step >= lo && !steep(b_lo - step) {
            b_lo -= step;
        }
        let mut b_hi = 0.0_f64.clamp(lo, hi);
        while b_hi + step <= hi && !steep(b_hi + step) {
            b_hi += step;
        }
        let radius_increase = GridFunction::sample_range(b_lo, b_hi, fit.spacing, &f);
        let n = ((hi - lo) / 5e-4).ceil() as usize;
        let outline = (0..=n)
            .map(|i| {
                let s = lo + (hi - lo) * i as f64 / n as f64;
                [s, f(s)[0]]
            })
            .collect();
        Self {
            name: name.into(),
            radius_increase,
            flange_back,
            outline,
        }
    }

    /// The S1002 wheel from its analytic definition (EN 13715), valid for −70 ≤ S ≤ 60 mm.
    pub fn s1002() -> Self {
        Self::s1002_with(&FitOptions::wheel())
    }

    pub fn s1002_with(fit: &FitOptions) -> Self {
        Self::from_function(
            "S1002",
            -0.070,
            0.060,
            EN13715_FLANGE_BACK,
            fit,
            s1002_radius_increase,
        )
    }

    /// A pure cone: f(s) = −λ·s on `[lo, hi]` (no flange), for analytic checks.
    pub fn cone(conicity: f64, lo: f64, hi: f64) -> Self {
        Self::from_function(
            format!("cone {conicity}"),
            lo,
            hi,
            EN13715_FLANGE_BACK,
            &FitOptions::wheel(),
            |s| [-conicity * s, -conicity, 0.0],
        )
    }

    /// Build from measured or exchanged points `[s, f]` (see `profile_io`).
    pub fn from_points(
        name: impl Into<String>,
        pts: &ProfilePoints,
        flange_back: f64,
        fit: &FitOptions,
    ) -> Result<Self, Error> {
        let clean = dedup(pts)?;
        let p = &clean.points;
        // the reference point is the one nearest the taping line
        let lo = p.iter().map(|q| q[0]).fold(f64::INFINITY, f64::min);
        let hi = p.iter().map(|q| q[0]).fold(f64::NEG_INFINITY, f64::max);
        if lo > 0.0 || hi < 0.0 {
            return Err(Error::input(
                Location::file(&pts.path),
                format!(
                    "the wheel profile does not reach its taping line s = 0 (lateral range {:.3} … {:.3} mm)",
                    lo * 1e3,
                    hi * 1e3
                ),
            ));
        }
        let iref = nearest(p, 0.0);
        let (i0, i1) =
            running_band(p, iref, fit.max_angle.tan()).map_err(|k| reversal_error(&clean, k))?;
        let band = &p[i0..=i1];
        require_band_width(&clean, band, 0.005, "wheel")?;
        let radius_increase = fit_points(band, fit.spacing, fit.window);
        Ok(Self {
            name: name.into(),
            radius_increase,
            flange_back,
            outline: clean.points.clone(),
        })
    }

    /// Lateral range of the running band [m].
    pub fn band(&self) -> (f64, f64) {
        (self.radius_increase.x_min(), self.radius_increase.x_max())
    }
}

/// S1002 rolling-radius increase F(S) and its derivatives, S in metres.
///
/// Source: EN 13715 S1002 sections A–H as circulated by H. Netter (DLR); coefficients from
/// `data/profiles/S1002_analytic_sections.csv` (cross-checked there against the Manchester
/// benchmark file `MBench_S1002_v3.prw` to 1.6e-6 mm). The formulas work in mm.
pub fn s1002_radius_increase(s: f64) -> [f64; 3] {
    let x = s * 1e3;
    let [f, d1, d2] = s1002_mm(x);
    [f * 1e-3, d1, d2 * 1e3]
}

// S1002 section boundaries [mm] (S1002_analytic_sections.csv, columns S_from/S_to)
const S1002_HG: f64 = -62.764705882;
const S1002_GF: f64 = -49.662510381;
const S1002_FE: f64 = -39.764473993;
const S1002_ED: f64 = -38.426669071;
const S1002_DC: f64 = -35.0;
const S1002_CB: f64 = -26.0;
const S1002_BA: f64 = 32.15796;

/// Circle section F = a + σ·√(b² − (S + c)²) and derivatives.
fn circle_section(x: f64, a: f64, b: f64, c: f64, sign: f64) -> [f64; 3] {
    let u = x + c;
    let q = (b * b - u * u).max(1e-300);
    let r = q.sqrt();
    [a + sign * r, -sign * u / r, -sign * b * b / (q * r)]
}

/// Polynomial Σ k_i x^i and its first two derivatives.
fn poly(x: f64, k: &[f64]) -> [f64; 3] {
    let (mut v, mut d1, mut d2) = (0.0, 0.0, 0.0);
    for &ki in k.iter().rev() {
        d2 = d2 * x + 2.0 * d1;
        d1 = d1 * x + v;
        v = v * x + ki;
    }
    [v, d1, d2]
}

fn s1002_mm(x: f64) -> [f64; 3] {
    if x < S1002_HG {
        // H: circle, flange back
        circle_section(x, 9.519259302, 20.5, 49.5, 1.0)
    } else if x < S1002_GF {
        // G: circle, flange tip
        circle_section(x, 16.0, 12.0, 55.0, 1.0)
    } else if x < S1002_FE {
        // F: circle
        circle_section(x, 8.83492413, 20.0, 58.558326413, 1.0)
    } else if x < S1002_ED {
        // E: line, the 70° flank: F = −AE − BE·S
        [-93.576667419 - 2.747477419 * x, -2.747477419, 0.0]
    } else if x < S1002_DC {
        // D: circle, flange root (concave): F = AD − √(BD² − (S+CD)²)
        circle_section(x, 16.446, 13.0, 26.210665, -1.0)
    } else if x < S1002_CB {
        // C: F = −AC − BC·S − CC·S² − … − HC·S⁷
        const K: [f64; 8] = [
            -4320.221063,
            -1038.384026,
            -106.5501873,
            -6.051367875,
            -0.2054332446,
            -0.004169739389,
            -4.687195829e-05,
            -2.25275554e-07,
        ];
        poly(x, &K)
    } else if x < S1002_BA {
        // B: F = AB − BB·S + CB·S² − DB·S³ + EB·S⁴ − FB·S⁵ + GB·S⁶ − HB·S⁷ + IB·S⁸
        const K: [f64; 9] = [
            0.0,
            -0.03358537058,
            0.001565681624,
            -2.810427944e-05,
            5.844240864e-08,
            -1.562379023e-08,
            5.309217349e-15,
            -5.957839843e-12,
            2.646656573e-13,
        ];
        poly(x, &K)
    } else {
        // A: line, F = AA − BA·S
        [1.36432364 - 0.066666667 * x, -0.066666667, 0.0]
    }
}

// ---------------------------------------------------------------------------------------------
// Rails

/// One piece of an arc-constructed rail head, in the rail's own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RailPiece {
    /// A convex circular arc from angle `a0` to `a1` (radians, measured at the centre from the
    /// +v axis), traversed from the gauge side to the field side.
    Arc {
        c: [f64; 2],
        r: f64,
        a0: f64,
        a1: f64,
    },
    /// A straight segment.
    Line { p0: [f64; 2], p1: [f64; 2] },
}

impl RailPiece {
    fn rotated(&self, beta: f64) -> Self {
        match *self {
            RailPiece::Arc { c, r, a0, a1 } => RailPiece::Arc {
                c: rotate(c, beta),
                r,
                a0: a0 + beta,
                a1: a1 + beta,
            },
            RailPiece::Line { p0, p1 } => RailPiece::Line {
                p0: rotate(p0, beta),
                p1: rotate(p1, beta),
            },
        }
    }

    fn length(&self) -> f64 {
        match *self {
            RailPiece::Arc { r, a0, a1, .. } => r * (a1 - a0).abs(),
            RailPiece::Line { p0, p1 } => (p1[0] - p0[0]).hypot(p1[1] - p0[1]),
        }
    }

    fn point_at(&self, t: f64) -> [f64; 2] {
        match *self {
            RailPiece::Arc { c, r, a0, a1 } => {
                let a = a0 + t * (a1 - a0);
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            }
            RailPiece::Line { p0, p1 } => {
                [p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1])]
            }
        }
    }

    /// Height, slope and second derivative of the piece as a function of v, if v lies on it.
    fn eval(&self, v: f64) -> Option<[f64; 3]> {
        match *self {
            RailPiece::Arc { c, r, a0, a1 } => {
                let u = v - c[0];
                if u.abs() > r {
                    return None;
                }
                let q = (r * r - u * u).max(0.0);
                let w = q.sqrt();
                // convex arc: the upper branch; check the angle lies on the piece
                let a = w.atan2(u);
                let (lo, hi) = (a0.min(a1), a0.max(a1));
                if a < lo - 1e-12 || a > hi + 1e-12 {
                    return None;
                }
                let w = w.max(1e-300);
                Some([c[1] + w, -u / w, -r * r / (w * w * w)])
            }
            RailPiece::Line { p0, p1 } => {
                let (lo, hi) = (p0[0].min(p1[0]), p0[0].max(p1[0]));
                if v < lo - 1e-15 || v > hi + 1e-15 || hi - lo < 1e-15 {
                    return None;
                }
                let m = (p1[1] - p0[1]) / (p1[0] - p0[0]);
                Some([p0[1] + m * (v - p0[0]), m, 0.0])
            }
        }
    }
}

/// Rotate a point anticlockwise by `beta` in the (v, z) plane.
fn rotate(p: [f64; 2], beta: f64) -> [f64; 2] {
    let (s, c) = beta.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// The shape behind a rail profile.
#[derive(Debug, Clone)]
enum RailShape {
    Pieces(Vec<RailPiece>),
    Points { points: ProfilePoints, window: f64 },
}

/// A rail head profile in its own frame (v > 0 toward the field side, z up).
#[derive(Debug, Clone)]
pub struct RailProfile {
    pub name: String,
    shape: RailShape,
}

/// Facts of an arc-constructed rail head (EN 13674-1), right half, mm.
struct RailHeadArcs {
    /// |v| where the R300 crown meets R80.
    v_300_80: f64,
    /// |v| where R80 meets R13.
    v_80_13: f64,
    /// Height of the 1:2.75 head underside at v = 0.
    z_underside: f64,
}

/// 54E1, variant A: tangent points 20.024/2 and 49.727/2 mm, underside through (0, −49.4) mm.
/// Source: EN 13674-1 geometry as implemented in rohrbecka/EN13674 `P54E1.swift`, via
/// `data/profiles/rail_head_arc_parameters.csv` (numbers only).
const RAIL_54E1: RailHeadArcs = RailHeadArcs {
    v_300_80: 20.024 / 2.0,
    v_80_13: 49.727 / 2.0,
    z_underside: -49.4,
};
/// 60E1, variant A: tangent points 20.456/2 and 52.053/2 mm, underside through (0, −51) mm.
/// Source as for [`RAIL_54E1`] (`P60E1.swift`).
const RAIL_60E1: RailHeadArcs = RailHeadArcs {
    v_300_80: 20.456 / 2.0,
    v_80_13: 52.053 / 2.0,
    z_underside: -51.0,
};

impl RailHeadArcs {
    /// The head outline from the gauge-side flank/underside corner over the crown to the
    /// field-side corner: R300 crown centred at (0, −300), tangent R80 and R13, a 1:20 flank down
    /// to the 1:2.75 underside (the R3 fillet is below any contact and is left out). Metres.
    fn pieces(&self) -> Vec<RailPiece> {
        let mm = 1e-3;
        // crown R300 centred at (0, −300)
        let c300 = [0.0, -300.0];
        let t1 = [
            self.v_300_80,
            -300.0 + (300.0_f64.powi(2) - self.v_300_80.powi(2)).sqrt(),
        ];
        // R80 is tangent to R300 at t1: its centre lies on the line from t1 to c300
        let c80 = [
            t1[0] + 80.0 / 300.0 * (c300[0] - t1[0]),
            t1[1] + 80.0 / 300.0 * (c300[1] - t1[1]),
        ];
        let t2 = [
            self.v_80_13,
            c80[1] + (80.0_f64.powi(2) - (self.v_80_13 - c80[0]).powi(2)).sqrt(),
        ];
        let c13 = [
            t2[0] + 13.0 / 80.0 * (c80[0] - t2[0]),
            t2[1] + 13.0 / 80.0 * (c80[1] - t2[1]),
        ];
        // R13 ends where its tangent is the 1:20 flank: outward normal (20, 1)/√401
        let n = 401.0_f64.sqrt();
        let t3 = [c13[0] + 13.0 * 20.0 / n, c13[1] + 13.0 / n];
        // the flank (direction (1, −20)) meets the underside z = z_u + v/2.75
        let t = (t3[1] - self.z_underside - t3[0] / 2.75) / (20.0 + 1.0 / 2.75);
        let corner = [t3[0] + t, t3[1] - 20.0 * t];
        let ang = |p: [f64; 2], c: [f64; 2]| (p[1] - c[1]).atan2(p[0] - c[0]);
        let m = |p: [f64; 2]| [p[0] * mm, p[1] * mm];
        let mirror = |p: [f64; 2]| [-p[0], p[1]];
        let mirror_angle = |a: f64| std::f64::consts::PI - a;
        // field side (right half), from the crown apex outward
        let a300 = ang(t1, c300);
        let a80 = (ang(t1, c80), ang(t2, c80));
        let a13 = (ang(t2, c13), ang(t3, c13));
        let arc = |c: [f64; 2], r: f64, a0: f64, a1: f64| RailPiece::Arc {
            c: m(c),
            r: r * mm,
            a0,
            a1,
        };
        vec![
            RailPiece::Line {
                p0: m(mirror(corner)),
                p1: m(mirror(t3)),
            },
            arc(mirror(c13), 13.0, mirror_angle(a13.1), mirror_angle(a13.0)),
            arc(mirror(c80), 80.0, mirror_angle(a80.1), mirror_angle(a80.0)),
            arc(c300, 300.0, mirror_angle(a300), a300),
            arc(c80, 80.0, a80.0, a80.1),
            arc(c13, 13.0, a13.0, a13.1),
            RailPiece::Line {
                p0: m(t3),
                p1: m(corner),
            },
        ]
    }
}

impl RailProfile {
    /// 54E1 head (EN 13674-1 arc construction, variant A), uncanted, origin at the crown apex.
    pub fn rail_54e1() -> Self {
        Self::from_pieces("54E1", RAIL_54E1.pieces())
    }
    /// 60E1 head (EN 13674-1 arc construction, variant A), uncanted, origin at the crown apex.
    pub fn rail_60e1() -> Self {
        Self::from_pieces("60E1", RAIL_60E1.pieces())
    }

    /// A knife-edge rail for analytic checks: a crown of small radius `rho` over ±60°, with
    /// tangent 60° flanks 20 mm long (deep enough to measure the gauge 14 mm down). Origin at
    /// the apex.
    pub fn knife_edge(rho: f64) -> Self {
        let c = [0.0, -rho];
        let (a_g, a_f) = (150f64.to_radians(), 30f64.to_radians());
        let end = |a: f64| [c[0] + rho * a.cos(), c[1] + rho * a.sin()];
        let (pg, pf) = (end(a_g), end(a_f));
        let d = 0.020;
        let down = 60f64.to_radians();
        let pieces = vec![
            RailPiece::Line {
                p0: [pg[0] - d * down.cos(), pg[1] - d * down.sin()],
                p1: pg,
            },
            RailPiece::Arc {
                c,
                r: rho,
                a0: a_g,
                a1: a_f,
            },
            RailPiece::Line {
                p0: pf,
                p1: [pf[0] + d * down.cos(), pf[1] - d * down.sin()],
            },
        ];
        Self::from_pieces(format!("knife edge R{:.2} mm", rho * 1e3), pieces)
    }

    /// An arc-constructed rail from its pieces (own frame, gauge side first).
    pub fn from_pieces(name: impl Into<String>, pieces: Vec<RailPiece>) -> Self {
        Self {
            name: name.into(),
            shape: RailShape::Pieces(pieces),
        }
    }

    /// A rail from points `[v, z]` (see `profile_io`); `window` is the smoothing half-width.
    pub fn from_points(name: impl Into<String>, points: ProfilePoints, window: f64) -> Self {
        Self {
            name: name.into(),
            shape: RailShape::Points { points, window },
        }
    }

    /// The outline in the rail's own frame, ordered from the gauge side to the field side.
    pub fn outline(&self) -> Vec<[f64; 2]> {
        match &self.shape {
            RailShape::Pieces(p) => dense_outline(p, 1e-5),
            RailShape::Points { points, .. } => points.points.clone(),
        }
    }

    /// Place the rail in the track: incline it by `inclination` [rad] so that its top faces the
    /// track centre, then position it (see [`RailPlacement`]).
    pub fn place(
        &self,
        inclination: f64,
        placement: RailPlacement,
        fit: &FitOptions,
    ) -> Result<PlacedRail, Error> {
        // the top faces the track centre (toward −v): rotate anticlockwise by the inclination,
        // which lowers the gauge side
        let beta = inclination;
        if matches!(placement, RailPlacement::WheelFrame { .. }) && inclination != 0.0 {
            return Err(Error::input(
                Location::None,
                format!(
                    "rail {}: a rail given in the wheel frame is already placed and inclined; use inclination none",
                    self.name
                ),
            ));
        }
        let (outline_rot, pieces_rot, clean) = match &self.shape {
            RailShape::Pieces(p) => {
                let pr: Vec<RailPiece> = p.iter().map(|q| q.rotated(beta)).collect();
                (dense_outline(&pr, 1e-5), Some(pr), None)
            }
            RailShape::Points { points, .. } => {
                let c = dedup(points)?;
                let rotated = c.points.iter().map(|q| rotate(*q, beta)).collect();
                (rotated, None, Some(c))
            }
        };
        // the top: highest point of the inclined rail
        let itop = (0..outline_rot.len())
            .max_by(|&a, &b| outline_rot[a][1].total_cmp(&outline_rot[b][1]))
            .expect("outline has points");
        let top = outline_rot[itop];
        // offsets from the inclined own frame to side-local track coordinates
        let (eta_shift, zeta_shift, gauge_point) = match placement {
            RailPlacement::Gauge { half_gauge, depth } => {
                let vg = gauge_face(&outline_rot, top[1] - depth).ok_or_else(|| {
                    Error::input(
                        Location::None,
                        format!(
                            "rail {}: the profile does not reach {:.1} mm below its top on the gauge side, so the gauge cannot be measured",
                            self.name,
                            depth * 1e3
                        ),
                    )
                })?;
                (half_gauge - vg, -top[1], [half_gauge, -depth])
            }
            RailPlacement::WheelFrame { taping_line } => {
                let vg = gauge_face(&outline_rot, top[1] - 0.014);
                let gp = vg.map_or([f64::NAN, f64::NAN], |v| [taping_line + v, top[1] - 0.014]);
                (taping_line, 0.0, gp)
            }
        };
        // running band around the top
        let max_slope = fit.max_angle.tan();
        let (i0, i1) = match running_band(&outline_rot, itop, max_slope) {
            Ok(b) => b,
            Err(k) => {
                return Err(match &clean {
                    Some(c) => reversal_error(c, k),
                    None => Error::input(
                        Location::None,
                        format!(
                            "rail {}: the inclined profile folds back on its running surface",
                            self.name
                        ),
                    ),
                });
            }
        };
        let band = &outline_rot[i0..=i1];
        let (lo, hi) = (band[0][0], band[band.len() - 1][0]);
        let height = match (&pieces_rot, &clean) {
            (Some(_), _) if !(hi - lo >= 0.005) => {
                // inclined far enough, the head offers no running surface to grid
                return Err(Error::input(
                    Location::None,
                    format!(
                        "rail {}: inclined by {inclination} rad, its running surface is only {:.2} mm wide",
                        self.name,
                        (hi - lo) * 1e3
                    ),
                ));
            }
            (Some(pr), _) => {
                let g = GridFunction::sample_range(lo, hi, fit.spacing, |v| {
                    let [z, d1, d2] = eval_pieces(pr, v);
                    [z, d1, d2]
                });
                shift_grid(&g, eta_shift, zeta_shift)
            }
            (None, Some(c)) => {
                require_band_width(c, band, 0.005, "rail")?;
                let window = match &self.shape {
                    RailShape::Points { window, .. } => *window,
                    RailShape::Pieces(_) => fit.window,
                };
                shift_grid(
                    &fit_points(band, fit.spacing, window),
                    eta_shift,
                    zeta_shift,
                )
            }
            (None, None) => unreachable!(),
        };
        let outline = outline_rot
            .iter()
            .map(|p| [p[0] + eta_shift, p[1] + zeta_shift])
            .collect();
        Ok(PlacedRail {
            name: self.name.clone(),
            height,
            rotation: beta,
            eta_shift,
            zeta_shift,
            gauge_point,
            top: [top[0] + eta_shift, top[1] + zeta_shift],
            outline,
        })
    }
}

/// How a rail is positioned laterally in the track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RailPlacement {
    /// The gauge face — the innermost point of the head between the top and `depth` below it —
    /// lies at `half_gauge` from the track centre line (EN 13848-1 measures the gauge 14 mm
    /// below the running surface). The top of the rail is at ζ = 0.
    Gauge { half_gauge: f64, depth: f64 },
    /// The rail coordinates are given in the profile frame of its wheel at the centred
    /// position: v is the lateral distance from the wheel's taping line, which lies at
    /// `taping_line` from the track centre (EN 15302 Annex D gives its rail this way).
    WheelFrame { taping_line: f64 },
}

/// A rail placed in the track, in side-local coordinates (η = |y_T|, ζ = z_T).
#[derive(Debug, Clone)]
pub struct PlacedRail {
    pub name: String,
    /// Rail height ζ(η) [m] over the running band.
    pub height: GridFunction,
    /// Rotation applied to the own frame [rad] (negative inclination).
    pub rotation: f64,
    eta_shift: f64,
    zeta_shift: f64,
    /// The gauge point (η, ζ): where the gauge is measured.
    pub gauge_point: [f64; 2],
    /// The top of the rail (η, ζ).
    pub top: [f64; 2],
    /// The whole outline in side-local coordinates, for drawing.
    pub outline: Vec<[f64; 2]>,
}

impl PlacedRail {
    /// A point given in side-local track coordinates, expressed in the rail's own profile frame.
    pub fn to_profile_frame(&self, eta: f64, zeta: f64) -> [f64; 2] {
        rotate(
            [eta - self.eta_shift, zeta - self.zeta_shift],
            -self.rotation,
        )
    }
}

/// Rail height from the rotated pieces: the first piece that covers v.
fn eval_pieces(pieces: &[RailPiece], v: f64) -> [f64; 3] {
    for p in pieces {
        if let Some(e) = p.eval(v) {
            return e;
        }
    }
    // v is inside the band by construction; fall back to the nearest end of a piece
    [f64::NAN; 3]
}

fn shift_grid(g: &GridFunction, dx: f64, dz: f64) -> GridFunction {
    let nodes = (0..g.len())
        .map(|i| {
            let [v, d1, d2] = g.node(i);
            [v + dz, d1, d2]
        })
        .collect();
    GridFunction::from_nodes(g.x_min() + dx, g.dx(), nodes)
}

/// Densely sampled outline of pieces (step ≤ `ds` along the arc length).
fn dense_outline(pieces: &[RailPiece], ds: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    for p in pieces {
        let n = (p.length() / ds).ceil().max(1.0) as usize;
        let start = usize::from(!out.is_empty());
        for i in start..=n {
            out.push(p.point_at(i as f64 / n as f64));
        }
    }
    out
}

/// The innermost lateral position (smallest v) of the outline at or above height `z_level`.
fn gauge_face(outline: &[[f64; 2]], z_level: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    let mut take = |v: f64| best = Some(best.map_or(v, |b: f64| b.min(v)));
    let mut reaches_below = false;
    for w in outline.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a[1] >= z_level {
            take(a[0]);
        }
        if (a[1] - z_level) * (b[1] - z_level) < 0.0 {
            let t = (z_level - a[1]) / (b[1] - a[1]);
            take(a[0] + t * (b[0] - a[0]));
        }
        if a[1] <= z_level || b[1] <= z_level {
            reaches_below = true;
        }
    }
    if let Some(last) = outline.last()
        && last[1] >= z_level
    {
        take(last[0]);
    }
    if reaches_below { best } else { None }
}

// ---------------------------------------------------------------------------------------------
// Point data: cleaning, running band, local fit

/// Drop points that repeat the previous one (closer than 1e-7 m = 1e-4 mm, the threshold CONTACT
/// uses, eve70a/CONTACT `read_profile.m`), and refuse files with too few points.
fn dedup(pts: &ProfilePoints) -> Result<ProfilePoints, Error> {
    let mut out = ProfilePoints {
        path: pts.path.clone(),
        points: Vec::with_capacity(pts.points.len()),
        lines: Vec::with_capacity(pts.points.len()),
    };
    for (k, p) in pts.points.iter().enumerate() {
        if let Some(q) = out.points.last()
            && (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-7
        {
            continue;
        }
        out.points.push(*p);
        out.lines.push(pts.lines.get(k).copied().unwrap_or(0));
    }
    if out.points.len() < 8 {
        return Err(Error::input(
            Location::file(&pts.path),
            format!(
                "a profile needs at least 8 distinct points, found {}",
                out.points.len()
            ),
        ));
    }
    // the profile is resampled every 0.05–0.1 mm over its width: a coordinate in the wrong unit
    // (µm, or a SIMPACK length unit off by powers of ten) would allocate a gigantic grid
    for (k, p) in out.points.iter().enumerate() {
        if !(p[0].abs() <= MAX_PROFILE_EXTENT && p[1].abs() <= MAX_PROFILE_EXTENT) {
            return Err(Error::input(
                out.location(k),
                format!(
                    "profile point ({}, {}) mm lies more than {} mm from the profile's origin: profiles span some 150 mm (is the length unit mm?)",
                    p[0] * 1e3,
                    p[1] * 1e3,
                    MAX_PROFILE_EXTENT * 1e3
                ),
            ));
        }
    }
    Ok(out)
}

/// Largest distance of a profile point from the profile's origin [m] (wheel and rail profiles
/// are some 150 mm wide).
pub const MAX_PROFILE_EXTENT: f64 = 1.0;

fn nearest(p: &[[f64; 2]], x: f64) -> usize {
    (0..p.len())
        .min_by(|&a, &b| (p[a][0] - x).abs().total_cmp(&(p[b][0] - x).abs()))
        .expect("points")
}

/// The running band around point `iref`: walk outward while the lateral coordinate increases and
/// the surface is not steeper than `max_slope`. A step back on a surface flatter than 45° is an
/// error (`Err(index)` of the offending point); on a steep face it ends the band (a vertical or
/// undercut face is not part of the running surface).
fn running_band(p: &[[f64; 2]], iref: usize, max_slope: f64) -> Result<(usize, usize), usize> {
    let check = |a: [f64; 2], b: [f64; 2]| -> Option<bool> {
        // Some(true) = continue, Some(false) = stop, None = error
        let dx = b[0] - a[0];
        let dz = b[1] - a[1];
        if dx <= 0.0 {
            if dz.abs() < dx.abs() {
                None
            } else {
                Some(false)
            }
        } else {
            Some(dz.abs() <= max_slope * dx)
        }
    };
    let mut hi = iref;
    while hi + 1 < p.len() {
        match check(p[hi], p[hi + 1]) {
            Some(true) => hi += 1,
            Some(false) => break,
            None => return Err(hi + 1),
        }
    }
    let mut lo = iref;
    while lo > 0 {
        match check(p[lo - 1], p[lo]) {
            Some(true) => lo -= 1,
            Some(false) => break,
            None => return Err(lo - 1),
        }
    }
    Ok((lo, hi))
}

fn reversal_error(pts: &ProfilePoints, k: usize) -> Error {
    let p = pts.points[k];
    Error::input(
        pts.location(k),
        format!(
            "the profile is not monotone in its lateral coordinate here (point {:.4}, {:.4} mm goes back on a running surface); profiles must be ordered along the surface",
            p[0] * 1e3,
            p[1] * 1e3
        ),
    )
}

fn require_band_width(
    pts: &ProfilePoints,
    band: &[[f64; 2]],
    min: f64,
    what: &str,
) -> Result<(), Error> {
    let w = band[band.len() - 1][0] - band[0][0];
    if band.len() < 8 || w < min {
        return Err(Error::input(
            Location::file(&pts.path),
            format!(
                "the {what} profile's running surface is only {:.2} mm wide ({} points): the file is truncated or not a {what} profile",
                w * 1e3,
                band.len()
            ),
        ));
    }
    Ok(())
}

/// Resample points (ordered, lateral coordinate increasing) into a [`GridFunction`]: at each
/// node, fit cubics y(σ), z(σ) along the arc length σ by tricube-weighted least squares over a
/// window of half-width `window` (widened to hold at least 6 points), then take value, slope
/// and curvature of the fitted curve where it crosses the node's lateral position. Fitting along
/// the arc length keeps steep faces (flange, gauge corner) well conditioned.
fn fit_points(band: &[[f64; 2]], spacing: f64, window: f64) -> GridFunction {
    let n = band.len();
    let mut sigma = Vec::with_capacity(n);
    let mut acc = 0.0;
    sigma.push(0.0);
    for w in band.windows(2) {
        acc += (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        sigma.push(acc);
    }
    let (lo, hi) = (band[0][0], band[n - 1][0]);
    let mut seg = 0usize;
    GridFunction::sample_range(lo, hi, spacing, |x| {
        // arc length where the polyline passes x (lateral coordinate increases along the band)
        while seg + 2 < n && band[seg + 1][0] < x {
            seg += 1;
        }
        let (a, b) = (band[seg], band[seg + 1]);
        let t = ((x - a[0]) / (b[0] - a[0])).clamp(0.0, 1.0);
        let s0 = sigma[seg] + t * (sigma[seg + 1] - sigma[seg]);
        local_cubic_fit(band, &sigma, s0, window, x)
    })
}

/// One node of [`fit_points`].
fn local_cubic_fit(p: &[[f64; 2]], sigma: &[f64], s0: f64, window: f64, x: f64) -> [f64; 3] {
    let n = p.len();
    // the window: points within `window`, at least 6
    let centre = sigma.partition_point(|&s| s < s0).min(n - 1);
    let (mut i0, mut i1) = (centre, centre);
    while i0 > 0 && s0 - sigma[i0 - 1] <= window {
        i0 -= 1;
    }
    while i1 + 1 < n && sigma[i1 + 1] - s0 <= window {
        i1 += 1;
    }
    while i1 - i0 + 1 < 6 && (i0 > 0 || i1 + 1 < n) {
        let left = if i0 > 0 {
            s0 - sigma[i0 - 1]
        } else {
            f64::INFINITY
        };
        let right = if i1 + 1 < n {
            sigma[i1 + 1] - s0
        } else {
            f64::INFINITY
        };
        if left <= right {
            i0 -= 1;
        } else {
            i1 += 1;
        }
    }
    let h = (s0 - sigma[i0]).max(sigma[i1] - s0).max(1e-12) * 1.0001;
    // normal equations of the weighted cubic fit in u = (σ − s0)/h
    let mut m = [[0.0; 4]; 4];
    let mut ry = [0.0; 4];
    let mut rz = [0.0; 4];
    for k in i0..=i1 {
        let u = (sigma[k] - s0) / h;
        let w = (1.0 - u.abs().powi(3)).powi(3).max(1e-6);
        let pw = [1.0, u, u * u, u * u * u];
        for i in 0..4 {
            for j in 0..4 {
                m[i][j] += w * pw[i] * pw[j];
            }
            ry[i] += w * pw[i] * p[k][0];
            rz[i] += w * pw[i] * p[k][1];
        }
    }
    let cy = solve4(m, ry);
    let cz = solve4(m, rz);
    // the parameter where the fitted curve crosses the lateral position x (Newton)
    let ev = |c: &[f64; 4], u: f64| {
        [
            c[0] + u * (c[1] + u * (c[2] + u * c[3])),
            (c[1] + u * (2.0 * c[2] + 3.0 * u * c[3])) / h,
            (2.0 * c[2] + 6.0 * u * c[3]) / (h * h),
        ]
    };
    let mut u = 0.0;
    for _ in 0..3 {
        let y = ev(&cy, u);
        if y[1].abs() < 1e-300 {
            break;
        }
        u += (x - y[0]) / y[1] / h;
    }
    let y = ev(&cy, u);
    let z = ev(&cz, u);
    let slope = z[1] / y[1];
    let curv = (y[1] * z[2] - z[1] * y[2]) / y[1].powi(3);
    [z[0], slope, curv]
}

/// Solve a 4×4 system by Gaussian elimination with partial pivoting.
fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> [f64; 4] {
    for col in 0..4 {
        let piv = (col..4)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .expect("rows");
        a.swap(col, piv);
        b.swap(col, piv);
        let d = a[col][col];
        if d.abs() < 1e-300 {
            continue;
        }
        let pivot_row = a[col];
        for r in col + 1..4 {
            let f = a[r][col] / d;
            for (x, p) in a[r].iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = [0.0; 4];
    for r in (0..4).rev() {
        let mut s = b[r];
        for c in r + 1..4 {
            s -= a[r][c] * x[c];
        }
        x[r] = if a[r][r].abs() < 1e-300 {
            0.0
        } else {
            s / a[r][r]
        };
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_csv(path: &str) -> Vec<Vec<f64>> {
        let t = crate::textdata::Table::read(std::path::Path::new(path)).unwrap();
        t.rows
    }

    const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../validation/data/profiles/");

    #[test]
    fn s1002_matches_the_sampled_definition_file() {
        // S1002_sampled_0p1mm.csv: S_mm, F_mm, z_up_mm, dF_dS
        let rows = read_csv(&format!("{DATA}S1002_sampled_0p1mm.csv"));
        let w = WheelProfile::s1002();
        let mut worst = 0.0_f64;
        for r in &rows {
            let s = r[0] * 1e-3;
            let exact = s1002_radius_increase(s)[0] * 1e3;
            worst = worst.max((exact - r[1]).abs());
            if w.radius_increase.contains(s) {
                // the grid interpolant: exact at nodes, smooth across the two published steps
                let near_step = (r[0] + 35.0).abs() < 0.15 || (r[0] + 26.0).abs() < 0.15;
                let tol = if near_step { 2e-4 } else { 1e-6 };
                let g = w.radius_increase.value(s) * 1e3;
                assert!(
                    (g - exact).abs() < tol,
                    "grid vs exact at S = {}: {}",
                    r[0],
                    g - exact
                );
            }
        }
        // the file's values are printed to 1e-6 mm; the published coefficient set has a 1.2e-4 mm step at −35
        assert!(worst < 2e-4, "{worst}");
        // fixed points of the definition
        assert!((s1002_mm(0.0)[0]).abs() < 1e-12);
        assert!((s1002_mm(-55.0)[0] - 28.0).abs() < 1e-6);
        assert!((s1002_mm(60.0)[0] + 2.636).abs() < 1e-3);
        // taping-line slope of −0.0336 (data README)
        assert!((s1002_mm(0.0)[1] + 0.03358537058).abs() < 1e-12);
    }

    #[test]
    fn s1002_slopes_match_central_differences() {
        for k in -690..600 {
            let x = f64::from(k) * 0.1 + 0.05;
            let [_, d1, d2] = s1002_mm(x);
            let h = 1e-4;
            let fd1 = (s1002_mm(x + h)[0] - s1002_mm(x - h)[0]) / (2.0 * h);
            let fd2 = (s1002_mm(x + h)[1] - s1002_mm(x - h)[1]) / (2.0 * h);
            // skip points next to section boundaries
            if [
                S1002_HG, S1002_GF, S1002_FE, S1002_ED, S1002_DC, S1002_CB, S1002_BA,
            ]
            .iter()
            .any(|b| (x - b).abs() < 2.0 * h)
            {
                continue;
            }
            assert!((d1 - fd1).abs() < 1e-5 * (1.0 + d1.abs()), "slope at {x}");
            assert!(
                (d2 - fd2).abs() < 1e-4 * (1.0 + d2.abs()),
                "curvature at {x}"
            );
        }
    }

    #[test]
    fn rail_54e1_arcs_match_parameter_table_and_sampled_head() {
        // derived centres and tangent points vs rail_head_arc_parameters.csv (4 decimals)
        let p = RAIL_54E1.pieces();
        let RailPiece::Arc { c, .. } = p[4] else {
            panic!()
        };
        assert!((c[0] * 1e3 - 7.3421).abs() < 1e-4 && (c[1] * 1e3 + 80.1225).abs() < 1e-4);
        let RailPiece::Arc { c, .. } = p[5] else {
            panic!()
        };
        assert!((c[0] * 1e3 - 22.0163).abs() < 1e-4 && (c[1] * 1e3 + 14.7492).abs() < 1e-4);
        let RailPiece::Line { p0, p1 } = p[6] else {
            panic!()
        };
        assert!((p0[0] * 1e3 - 35.0001).abs() < 1e-4 && (p0[1] * 1e3 + 14.1001).abs() < 1e-4);
        assert!((p1[0] * 1e3 - 36.1085).abs() < 2e-4 && (p1[1] * 1e3 + 36.2696).abs() < 2e-4);
        // every point of the sampled head lies on our outline (above the R3 fillet)
        let rows = read_csv(&format!(
            "{DATA}rail_54E1_variantA_EN13674_head_uncanted.csv"
        ));
        let outline = RailProfile::rail_54e1().outline();
        let mut worst = 0.0_f64;
        for r in rows.iter().filter(|r| r[1] > -33.0) {
            let (v, z) = (r[0] * 1e-3, r[1] * 1e-3);
            let d = outline
                .windows(2)
                .map(|w| seg_dist([v, z], w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(d);
        }
        assert!(worst < 2e-7, "worst distance {} mm", worst * 1e3);
    }

    fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
        let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
        let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / (dx * dx + dz * dz)).clamp(0.0, 1.0);
        (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dz)
    }

    #[test]
    fn placed_54e1_at_1_in_20_gauge_and_curvature() {
        let rail = RailProfile::rail_54e1();
        let beta = (1.0_f64 / 20.0).atan();
        let placed = rail
            .place(
                beta,
                RailPlacement::Gauge {
                    half_gauge: 0.7175,
                    depth: 0.014,
                },
                &FitOptions::rail(),
            )
            .unwrap();
        // the top is at ζ = 0 and the rail surface 14 mm below it reaches η = 717.5 mm
        let h = &placed.height;
        let top = (0..h.len()).map(|i| h.node(i)[0]).fold(f64::MIN, f64::max);
        assert!(top.abs() < 1e-9, "{top}");
        assert!(h.x_min() < 0.7175 + 1e-4, "band starts at {}", h.x_min());
        // at 1:20 the top lies on the field-side R80 arc: the R300 crown only turns its normal
        // by ±10.012/300 rad = ±1.9°, less than the 2.86° inclination. The curvature there is
        // 1/80 mm (convex: second derivative −1/R), the slope zero (the top comes from the
        // outline sampled every 0.01 mm: |slope| ≤ 0.01/80)
        let [_, slope, d2] = h.eval(placed.top[0]);
        assert!(slope.abs() < 1.3e-4, "{slope}");
        assert!((d2 + 1.0 / 0.080).abs() < 1e-6, "{d2}");
        // in the rail's own frame the top is the R80 point whose normal is tilted by β
        let top_own = placed.to_profile_frame(placed.top[0], placed.top[1]);
        let c80 = [7.3421e-3, -80.1225e-3];
        let expect = [c80[0] + 0.080 * beta.sin(), c80[1] + 0.080 * beta.cos()];
        // (the top is located to within half the 0.01 mm outline step)
        assert!(
            (top_own[0] - expect[0]).abs() < 5e-6,
            "top at {top_own:?}, expected {expect:?}"
        );
        assert!((top_own[1] - expect[1]).abs() < 5e-7);
    }

    #[test]
    fn point_fit_recovers_circle_curvature() {
        use std::f64::consts::FRAC_PI_2;
        // points every 0.2 mm on a circle of radius 13 mm, ±57° about the top, x increasing
        let r = 0.013;
        let pts: Vec<[f64; 2]> = (-65..=65)
            .map(|k| {
                let a = FRAC_PI_2 - f64::from(k) * 0.0002 / r;
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        let g = fit_points(&pts, 5e-5, 1e-3);
        // a local cubic over ±1 mm follows a 13 mm circle to O(w⁴/R³) ≈ 0.06 µm in height
        for &x in &[-0.008, -0.004, 0.0, 0.005, 0.009] {
            let [z, d1, d2] = g.eval(x);
            let w = (r * r - x * x).sqrt();
            assert!((z - w).abs() < 1e-7, "height at {x}: {}", z - w);
            assert!((d1 + x / w).abs() < 1e-4, "slope at {x}: {}", d1 + x / w);
            let k = d2 / (1.0 + d1 * d1).powf(1.5);
            assert!((k * r + 1.0).abs() < 0.01, "curvature {k} at {x}");
        }
    }

    #[test]
    fn running_band_stops_at_faces_and_rejects_folds() {
        let p = vec![
            [0.0, 0.0],
            [1.0, 0.1],
            [2.0, 0.2],
            [2.0, 5.0], // vertical face: band ends at index 2
            [1.5, 9.0],
        ];
        assert_eq!(running_band(&p, 0, 10.0), Ok((0, 2)));
        let q = vec![[0.0, 0.0], [1.0, 0.1], [0.5, 0.2], [2.0, 0.3]];
        assert_eq!(running_band(&q, 0, 10.0), Err(2));
    }
}
