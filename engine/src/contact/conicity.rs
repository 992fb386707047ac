//! Equivalent conicity per EN 15302 (successor of UIC 519) from a rolling-radius difference
//! function Δr(y): the integration ("harmonic linearisation") method of Annex B and the linear
//! regression method of Annex C, for a list of amplitudes.
//!
//! Works from any Δr(y) — a contact table or a Δr table file — and knows nothing about
//! profiles. Δr is linear between its samples (the Annex E reference values follow that
//! reading: see the validation report).
//!
//! Integration method (EN 15302 Annex B, `docs/sources.md` \[EN 15302\]). The kinematic
//! motion of a wheelset, y'' = −Δr(y)/(e·r0), has the first integral ψ² = (2/(e·r0))·(Φ(y₊) − Φ(y)) with
//! Φ = ∫Δr dy. An oscillation of amplitude ŷ runs between turning points y₋ < y₊ with
//! y₊ − y₋ = 2ŷ and Φ(y₊) = Φ(y₋) (equal energy; for asymmetric Δr the centre shifts, and the
//! oscillation surrounds the equilibrium where Δr changes sign). Its wavelength is
//! λ = 2·∫dy/ψ, and the cone with the same Klingel wavelength has
//! tan γe = 2π²·e·r0/λ² = (π/I)², I = ∫_{y₋}^{y₊} dy/√(Φ(y₊) − Φ(y)); e·r0 cancels.
//! I is integrated with y = y_c + ŷ·sin θ (which removes the square-root singularities at the
//! turning points) by Gauss–Legendre quadrature on each piece between Δr samples.
//!
//! Regression method (EN 15302 Annex C, our reading — `docs/sources.md` \[EN 15302\]): Δr is
//! fitted by a straight line over the oscillation range [y₋, y₊] (continuous least squares on the
//! piecewise-linear Δr); tan γe = slope/2.
//!
//! Conventions: y > 0 toward the left rail, Δr = r_left − r_right (engine, `NOTATION.md`);
//! EN 15302 Annex E files use y > 0 toward the right rail and Δr = r_right − r_left and are
//! mirrored at load time. The equivalent conicity is the same in both.

use std::path::{Path, PathBuf};

use crate::diag::{Error, Location};
use crate::textdata::Table;

/// Sign convention of a Δr table file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DeltaRConvention {
    /// The engine's: y > 0 toward the left rail, Δr = r_left − r_right.
    #[default]
    Engine,
    /// EN 15302 Annex E: y > 0 toward the right rail, Δr = r_right − r_left.
    En15302,
}

/// Which EN 15302 method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ConicityMethod {
    /// Annex B: integration of the kinematic equation (harmonic linearisation).
    #[default]
    Harmonic,
    /// Annex C: linear regression of Δr over the oscillation range.
    Regression,
}

/// A rolling-radius difference function, linear between samples (engine convention, metres).
#[derive(Debug, Clone)]
pub struct DeltaRFunction {
    y: Vec<f64>,
    dr: Vec<f64>,
    /// Φ(y_i) = ∫_{y_0}^{y_i} Δr dy.
    phi: Vec<f64>,
    /// The file it came from, for messages.
    pub source: Option<PathBuf>,
}

/// The conicity at one amplitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConicityPoint {
    /// Amplitude ŷ [m] (half the peak-to-peak lateral motion).
    pub amplitude: f64,
    /// Equivalent conicity tan γe [-].
    pub tan_gamma_e: f64,
    /// Turning points of the oscillation [m].
    pub y_minus: f64,
    pub y_plus: f64,
}

/// The EN 15302 Annex F tolerance on tan γe: ±min(0.05, 0.5·tan γe).
pub fn en15302_tolerance(tan_gamma_e: f64) -> f64 {
    (0.5 * tan_gamma_e.abs()).min(0.05)
}

/// Klingel wavelength of a cone with conicity `tan_gamma_e`: λ = 2π·√(e·r0/(2·tan γe)), with
/// `e` the distance between the contact points and `r0` the rolling radius (EN 15302 Annex B;
/// `docs/sources.md` \[Klingel 1883\]).
pub fn klingel_wavelength(tan_gamma_e: f64, e: f64, r0: f64) -> f64 {
    2.0 * std::f64::consts::PI * (e * r0 / (2.0 * tan_gamma_e)).sqrt()
}

impl DeltaRFunction {
    /// From samples in the engine convention (metres); `y` must increase strictly.
    pub fn new(y: Vec<f64>, dr: Vec<f64>) -> Result<Self, Error> {
        if y.len() != dr.len() || y.len() < 3 {
            return Err(Error::input(
                Location::None,
                format!(
                    "a Δr function needs at least 3 samples of y and Δr ({} and {} given)",
                    y.len(),
                    dr.len()
                ),
            ));
        }
        if let Some(k) = (1..y.len()).find(|&k| y[k] <= y[k - 1] || y[k].is_nan()) {
            return Err(Error::input(
                Location::None,
                format!(
                    "Δr samples: y must increase strictly ({} mm follows {} mm)",
                    y[k] * 1e3,
                    y[k - 1] * 1e3
                ),
            ));
        }
        if let Some(v) = y.iter().chain(&dr).find(|v| !v.is_finite()) {
            return Err(Error::input(
                Location::None,
                format!("Δr samples: {v} is not finite"),
            ));
        }
        let mut phi = Vec::with_capacity(y.len());
        phi.push(0.0);
        for k in 1..y.len() {
            let h = y[k] - y[k - 1];
            phi.push(phi[k - 1] + 0.5 * h * (dr[k] + dr[k - 1]));
        }
        Ok(Self {
            y,
            dr,
            phi,
            source: None,
        })
    }

    /// Read a CSV/whitespace table with columns `y_mm, delta_r_mm` (by header, else the first
    /// two columns) in the given convention, converting to the engine convention and metres.
    pub fn read(path: &Path, convention: DeltaRConvention) -> Result<Self, Error> {
        // only these two columns matter: a contact table's other columns may hold NaN
        let text = crate::diag::read_text(path)?;
        let t = Table::parse_needing(path, &text, &["y_mm", "delta_r_mm"])?;
        Self::from_table_text(&t, Some(&text), convention)
    }

    /// As [`read`](Self::read), from a table already read.
    pub fn from_table(t: &Table, convention: DeltaRConvention) -> Result<Self, Error> {
        Self::from_table_text(t, None, convention)
    }

    /// From a table and, when known, its text (to point at the cell of an error).
    fn from_table_text(
        t: &Table,
        text: Option<&str>,
        convention: DeltaRConvention,
    ) -> Result<Self, Error> {
        let cell = |line: usize, j: usize| match text {
            Some(text) => crate::textdata::field_location(&t.path, text, line, j),
            None => Location::line(&t.path, line),
        };
        let (jy, jd) = match (
            &t.header,
            t.find_column("y_mm"),
            t.find_column("delta_r_mm"),
        ) {
            (_, Some(a), Some(b)) => (a, b),
            (None, _, _) if t.ncols() >= 2 => (0, 1),
            (Some(_), _, _) => {
                let missing = if t.find_column("y_mm").is_none() {
                    "y_mm"
                } else {
                    "delta_r_mm"
                };
                t.column_named(missing)?;
                unreachable!("column_named fails for a missing column")
            }
            _ => {
                // where the second column is missing
                return Err(Error::input(
                    cell(t.row_lines[0], 1),
                    "a Δr table needs two columns: y_mm, delta_r_mm",
                ));
            }
        };
        if t.nrows() < 3 {
            return Err(Error::input(
                Location::file(&t.path),
                format!("a Δr table needs at least 3 rows, found {}", t.nrows()),
            ));
        }
        // the columns used must be finite (a table read with other columns allowed to be NaN)
        for (k, row) in t.rows.iter().enumerate() {
            if let Some(&(j, _)) = [(jy, "y"), (jd, "Δr")]
                .iter()
                .find(|(j, _)| !row[*j].is_finite())
            {
                return Err(Error::input(
                    cell(t.row_lines[k], j),
                    format!(
                        "value {} in column {} is not a finite number",
                        row[j],
                        j + 1
                    ),
                ));
            }
        }
        // at the y of the first row out of order, in whichever column y is
        if let Some(k) = (1..t.nrows()).find(|&k| t.rows[k][jy] <= t.rows[k - 1][jy]) {
            return Err(Error::input(
                cell(t.row_lines[k], jy),
                format!(
                    "y_mm must increase strictly: {} follows {}",
                    t.rows[k][jy],
                    t.rows[k - 1][jy]
                ),
            ));
        }
        let mut y: Vec<f64> = t.column(jy).iter().map(|v| v * 1e-3).collect();
        let mut dr: Vec<f64> = t.column(jd).iter().map(|v| v * 1e-3).collect();
        if convention == DeltaRConvention::En15302 {
            // mirror: y_engine = −y_EN, Δr_engine = r_L − r_R = −Δr_EN; keep y increasing
            y = y.iter().rev().map(|v| -v).collect();
            dr = dr.iter().rev().map(|v| -v).collect();
        }
        let mut f = Self::new(y, dr).map_err(|e| match e {
            Error::Input(mut d) => {
                d.location = Location::file(&t.path);
                Error::Input(d)
            }
            other => other,
        })?;
        f.source = Some(t.path.clone());
        Ok(f)
    }

    /// Sample positions [m].
    pub fn y(&self) -> &[f64] {
        &self.y
    }
    /// Δr at the samples [m].
    pub fn values(&self) -> &[f64] {
        &self.dr
    }
    /// Covered range of y [m].
    pub fn range(&self) -> (f64, f64) {
        (self.y[0], self.y[self.y.len() - 1])
    }

    /// Segment index k with y_k ≤ x < y_{k+1} (clamped).
    #[inline]
    fn segment(&self, x: f64) -> usize {
        let k = self.y.partition_point(|&v| v <= x);
        k.saturating_sub(1).min(self.y.len() - 2)
    }

    /// Δr at `x` (linear; extrapolated outside the range).
    pub fn value(&self, x: f64) -> f64 {
        let k = self.segment(x);
        let t = (x - self.y[k]) / (self.y[k + 1] - self.y[k]);
        self.dr[k] + t * (self.dr[k + 1] - self.dr[k])
    }

    /// Φ(x) = ∫_{y_0}^{x} Δr, exact for the piecewise-linear Δr.
    #[inline]
    fn integral_in(&self, k: usize, x: f64) -> f64 {
        let h = self.y[k + 1] - self.y[k];
        let t = x - self.y[k];
        let m = (self.dr[k + 1] - self.dr[k]) / h;
        self.phi[k] + t * (self.dr[k] + 0.5 * m * t)
    }
    fn integral(&self, x: f64) -> f64 {
        self.integral_in(self.segment(x), x)
    }

    /// The equilibrium: where Δr changes sign from negative to positive (the bottom of the
    /// potential −Φ), nearest y = 0; the middle of a zero plateau.
    fn equilibrium(&self) -> Option<f64> {
        let mut best: Option<f64> = None;
        let mut consider = |x: f64| {
            if best.is_none_or(|b| x.abs() < b.abs()) {
                best = Some(x);
            }
        };
        let n = self.y.len();
        let mut k = 0;
        while k < n {
            if self.dr[k] == 0.0 {
                // a run of zeros: an equilibrium if Δr is ≤ 0 before and ≥ 0 after
                let start = k;
                while k + 1 < n && self.dr[k + 1] == 0.0 {
                    k += 1;
                }
                let before_negative = start == 0 || self.dr[start - 1] < 0.0;
                let after_positive = k + 1 == n || self.dr[k + 1] > 0.0;
                if before_negative && after_positive {
                    consider(0.5 * (self.y[start] + self.y[k]));
                }
            } else if k + 1 < n && self.dr[k] < 0.0 && self.dr[k + 1] > 0.0 {
                let t = -self.dr[k] / (self.dr[k + 1] - self.dr[k]);
                consider(self.y[k] + t * (self.y[k + 1] - self.y[k]));
            }
            k += 1;
        }
        best
    }

    /// Turning points (y₋, y₊) of the oscillation of amplitude `a`, if the table covers it.
    pub fn orbit(&self, a: f64) -> Result<(f64, f64), OrbitError> {
        let yeq = self.equilibrium().ok_or(OrbitError::NoEquilibrium)?;
        let (ymin, ymax) = self.range();
        let w = 2.0 * a;
        if w > ymax - ymin {
            return Err(OrbitError::NotCovered);
        }
        // P(y₋) = Φ(y₋ + 2ŷ) − Φ(y₋) has a root with y₋ ≤ y_eq ≤ y₋ + 2ŷ
        let p = |x: f64| self.integral(x + w) - self.integral(x);
        let mut lo = yeq - w;
        let mut hi = yeq;
        if lo < ymin {
            lo = ymin;
            if p(lo) > 0.0 {
                return Err(OrbitError::NotCovered);
            }
        }
        if hi + w > ymax {
            hi = ymax - w;
            if p(hi) < 0.0 {
                return Err(OrbitError::NotCovered);
            }
        }
        if lo > hi {
            return Err(OrbitError::NotCovered);
        }
        let (mut plo, mut phi) = (p(lo), p(hi));
        if plo == 0.0 {
            return Ok((lo, lo + w));
        }
        if phi == 0.0 {
            return Ok((hi, hi + w));
        }
        // Illinois false position on P, which increases with y₋ where Δr increases
        let mut side = 0i8;
        let mut x = lo;
        for _ in 0..200 {
            x = (lo * phi - hi * plo) / (phi - plo);
            if !(x > lo && x < hi) {
                x = 0.5 * (lo + hi);
            }
            let px = p(x);
            if px == 0.0 || hi - lo < 1e-15 {
                break;
            }
            if (px < 0.0) == (plo < 0.0) {
                lo = x;
                plo = px;
                if side == -1 {
                    phi *= 0.5;
                }
                side = -1;
            } else {
                hi = x;
                phi = px;
                if side == 1 {
                    plo *= 0.5;
                }
                side = 1;
            }
        }
        Ok((x, x + w))
    }

    /// The largest amplitude the table covers (to 1 µm), 0 if none.
    pub fn max_amplitude(&self) -> f64 {
        let (ymin, ymax) = self.range();
        let (mut lo, mut hi) = (0.0, 0.5 * (ymax - ymin));
        if self.orbit(hi).is_ok() {
            return hi;
        }
        // bisection to 0.1 µm: a bounded number of halvings for any finite range (an infinite
        // one would never shrink)
        for _ in 0..2100 {
            if !(hi - lo > 1e-7) {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if self.orbit(mid).is_ok() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// Integration method: tan γe = (π / I)² for the orbit (y₋, y₊).
    ///
    /// I is summed over pieces between Δr samples (Δr is linear on each, so the integrand is
    /// smooth there). Pieces where Q = Φ(y₊) − Φ(y) stays within a factor 1.5 of itself are
    /// integrated in y by 8-point Gauss–Legendre; the others — those reaching a turning point,
    /// where 1/√Q is singular — in θ (y = y_c + ŷ sin θ, which removes the singularity) by
    /// 16-point Gauss–Legendre.
    fn harmonic(&self, ym: f64, yp: f64) -> Result<f64, String> {
        use std::f64::consts::{FRAC_PI_2, PI};
        let a = 0.5 * (yp - ym);
        let yc = 0.5 * (yp + ym);
        let phi_top = self.integral(yp);
        let scale = self
            .phi
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()))
            .max(1e-300);
        let k1 = self.segment(yp);
        let mut total = 0.0;
        let mut max_q = 0.0_f64;
        let sign_error = |y: f64| {
            format!(
                "Δr changes sign inside the oscillation (at y = {:.3} mm): no simple oscillation",
                y * 1e3
            )
        };
        // piece [ya, yb] inside segment j
        let (mut ya, mut qa, mut j) = (ym, 0.0_f64, self.segment(ym));
        let mut k = j + 1;
        loop {
            let interior = k <= k1 && self.y[k] < yp - 1e-9 * a;
            if interior && self.y[k] <= ya + 1e-9 * a {
                // a sample (numerically) at the turning point does not split the integral;
                // the piece starts in the segment that follows it
                j = k;
                k += 1;
                continue;
            }
            let (yb, qb) = if interior {
                (self.y[k], phi_top - self.integral_in(j, self.y[k]))
            } else {
                (yp, 0.0)
            };
            max_q = max_q.max(qb);
            if qb < -1e-12 * scale {
                return Err(sign_error(yb));
            }
            let smooth = qa > 0.0 && qb > 0.0 && qa.min(qb) > qa.max(qb) / 1.5;
            let mut sum = 0.0;
            if smooth {
                let (c, h) = (0.5 * (ya + yb), 0.5 * (yb - ya));
                for &(x, w) in &GAUSS8_HALF {
                    for y in [c - x * h, c + x * h] {
                        let q = phi_top - self.integral_in(j, y);
                        max_q = max_q.max(q);
                        sum += w / q.sqrt();
                    }
                }
                sum *= h;
            } else {
                let t0 = if ya <= ym {
                    -FRAC_PI_2
                } else {
                    ((ya - yc) / a).clamp(-1.0, 1.0).asin()
                };
                let t1 = if interior {
                    ((yb - yc) / a).clamp(-1.0, 1.0).asin()
                } else {
                    FRAC_PI_2
                };
                let (c, h) = (0.5 * (t0 + t1), 0.5 * (t1 - t0));
                for &(x, w) in &GAUSS16_HALF {
                    for th in [c - x * h, c + x * h] {
                        let (sn, co) = th.sin_cos();
                        let y = yc + a * sn;
                        let q = phi_top - self.integral_in(j, y);
                        max_q = max_q.max(q);
                        if q < -1e-12 * scale {
                            return Err(sign_error(y));
                        }
                        if q > 0.0 {
                            sum += w * a * co / q.sqrt();
                        } else if co > 1e-6 {
                            // Δr ≡ 0 here: the motion never leaves this point
                            sum = f64::INFINITY;
                        }
                        // (q ≤ 0 within 1e-6 rad of a turning point is rounding; the integrand
                        // is finite there and the node's share negligible)
                    }
                }
                sum *= h;
            }
            total += sum;
            if !interior {
                break;
            }
            ya = yb;
            qa = qb;
            j = k;
            k += 1;
        }
        if max_q <= 1e-14 * scale || !total.is_finite() {
            // Δr vanishes over the orbit: no restoring effect, infinite wavelength
            return Ok(0.0);
        }
        Ok((PI / total).powi(2))
    }

    /// Regression method: half the slope of the least-squares line through Δr on [y₋, y₊].
    fn regression(&self, ym: f64, yp: f64) -> f64 {
        let yc = 0.5 * (ym + yp);
        // ∫(y − y_c)·Δr dy, exact per linear piece (Simpson is exact for quadratics)
        let mut num = 0.0;
        let mut k = self.segment(ym);
        let mut a = ym;
        while a < yp {
            let b = self.y[k + 1].min(yp);
            let lin = |y: f64| {
                let t = (y - self.y[k]) / (self.y[k + 1] - self.y[k]);
                (y - yc) * (self.dr[k] + t * (self.dr[k + 1] - self.dr[k]))
            };
            num += (b - a) / 6.0 * (lin(a) + 4.0 * lin(0.5 * (a + b)) + lin(b));
            if k + 2 >= self.y.len() {
                break;
            }
            a = b;
            k += 1;
        }
        let den = (yp - ym).powi(3) / 12.0;
        0.5 * num / den
    }
}

/// Why an amplitude cannot be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrbitError {
    /// The oscillation needs Δr beyond the table.
    NotCovered,
    /// Δr never changes sign from negative to positive: there is no kinematic oscillation.
    NoEquilibrium,
}

// 8-point Gauss–Legendre rule on [−1, 1]: positive nodes and weights (Abramowitz & Stegun,
// Table 25.4).
const GAUSS8_HALF: [(f64, f64); 4] = [
    (0.1834346424956498, 0.362683783378362),
    (0.525532409916329, 0.3137066458778873),
    (0.7966664774136267, 0.2223810344533745),
    (0.9602898564975363, 0.1012285362903763),
];

// 16-point Gauss–Legendre rule on [−1, 1]: the positive nodes and their weights (Abramowitz &
// Stegun, Table 25.4).
const GAUSS16_HALF: [(f64, f64); 8] = [
    (0.0950125098376374, 0.1894506104550685),
    (0.2816035507792589, 0.1826034150449236),
    (0.4580167776572274, 0.1691565193950025),
    (0.6178762444026438, 0.1495959888165767),
    (0.755404408355003, 0.1246289712555339),
    (0.8656312023878318, 0.0951585116824928),
    (0.9445750230732326, 0.0622535239386479),
    (0.9894009349916499, 0.0271524594117541),
];

/// Equivalent conicity at each amplitude [m]. Fails, naming the table, if an amplitude needs
/// Δr beyond the table (see [`DeltaRFunction::max_amplitude`]) or has no oscillation.
pub fn equivalent_conicity(
    delta_r: &DeltaRFunction,
    amplitudes: &[f64],
    method: ConicityMethod,
) -> Result<Vec<ConicityPoint>, Error> {
    let loc = || {
        delta_r
            .source
            .as_ref()
            .map_or(Location::None, |p| Location::file(p.clone()))
    };
    let mut out = Vec::with_capacity(amplitudes.len());
    for &a in amplitudes {
        if !(a.is_finite() && a > 0.0) {
            return Err(Error::input(
                Location::None,
                format!("amplitude {} mm: amplitudes must be positive", a * 1e3),
            ));
        }
        let (ym, yp) = delta_r.orbit(a).map_err(|e| {
            let (lo, hi) = delta_r.range();
            let msg = match e {
                OrbitError::NotCovered => format!(
                    "the Δr table covers y = {:.2} … {:.2} mm, too short for an amplitude of {:.2} mm (the largest covered amplitude is {:.2} mm)",
                    lo * 1e3,
                    hi * 1e3,
                    a * 1e3,
                    delta_r.max_amplitude() * 1e3
                ),
                OrbitError::NoEquilibrium => {
                    "Δr never changes sign from negative to positive: there is no kinematic oscillation to linearise".to_string()
                }
            };
            Error::input(loc(), msg)
        })?;
        let tan_gamma_e = match method {
            ConicityMethod::Harmonic => delta_r
                .harmonic(ym, yp)
                .map_err(|m| Error::input(loc(), format!("amplitude {:.2} mm: {m}", a * 1e3)))?,
            ConicityMethod::Regression => delta_r.regression(ym, yp),
        };
        out.push(ConicityPoint {
            amplitude: a,
            tan_gamma_e,
            y_minus: ym,
            y_plus: yp,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(lo: f64, hi: f64, h: f64, f: impl Fn(f64) -> f64) -> DeltaRFunction {
        let n = ((hi - lo) / h).round() as usize;
        let y: Vec<f64> = (0..=n).map(|i| lo + h * i as f64).collect();
        let dr = y.iter().map(|&v| f(v)).collect();
        DeltaRFunction::new(y, dr).unwrap()
    }

    #[test]
    fn cone_on_knife_edge_gives_its_conicity_at_every_amplitude() {
        // Δr = 2λy (Klingel's cone); samples 0.1 mm apart
        for lambda in [0.02, 0.15, 0.4] {
            let f = grid(-0.01, 0.01, 1e-4, |y| 2.0 * lambda * y);
            // amplitudes between samples and on them (turning points at a sample)
            let mut amps: Vec<f64> = (1..=40).map(|k| f64::from(k) * 2.3e-4).collect();
            amps.extend([1e-3, 2e-3, 5e-3]);
            for m in [ConicityMethod::Harmonic, ConicityMethod::Regression] {
                for p in equivalent_conicity(&f, &amps, m).unwrap() {
                    assert!(
                        (p.tan_gamma_e - lambda).abs() < 1e-9 * lambda,
                        "{m:?} {p:?}"
                    );
                    assert!((p.y_minus + p.amplitude).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn shifted_cone_gives_its_conicity() {
        // asymmetric: a constant radius offset (unequal diameters) moves the centre only
        let f = grid(-0.01, 0.01, 1e-4, |y| 2.0 * 0.2 * y - 1e-3);
        let amps = [1e-3, 2.5e-3, 4e-3];
        for p in equivalent_conicity(&f, &amps, ConicityMethod::Harmonic).unwrap() {
            assert!((p.tan_gamma_e - 0.2).abs() < 1e-9, "{p:?}");
            let centre = 0.5 * (p.y_minus + p.y_plus);
            assert!((centre - 2.5e-3).abs() < 1e-9, "centre {centre}");
        }
    }

    /// Δr = 0 for |y| < a0, cone of conicity λ outside: free flight across the dead band plus
    /// two harmonic half-arcs. Per wavelength, with k = √(2λ/(e r0)): L = 2π/k + 4·a0/(k(ŷ−a0)),
    /// so tan γe = λ / (1 + 2a0/(π(ŷ − a0)))² (derived here from the Klingel integral).
    #[test]
    fn dead_band_cone_matches_closed_form() {
        let (lambda, a0) = (0.25, 1e-3);
        let f = grid(-0.01, 0.01, 1e-4, |y| {
            if y.abs() <= a0 {
                0.0
            } else {
                2.0 * lambda * (y - a0 * y.signum())
            }
        });
        for k in 1..=30 {
            let amp = a0 + f64::from(k) * 2.1e-4;
            let p = equivalent_conicity(&f, &[amp], ConicityMethod::Harmonic).unwrap()[0];
            let exact = lambda / (1.0 + 2.0 * a0 / (std::f64::consts::PI * (amp - a0))).powi(2);
            assert!(
                (p.tan_gamma_e - exact).abs() < 1e-8 * exact,
                "ŷ = {amp}: {} vs {exact}",
                p.tan_gamma_e
            );
        }
        // inside the dead band the wavelength is infinite
        let p = equivalent_conicity(&f, &[0.8e-3], ConicityMethod::Harmonic).unwrap()[0];
        assert_eq!(p.tan_gamma_e, 0.0);
    }

    #[test]
    fn too_short_tables_and_missing_equilibria_are_errors() {
        let f = grid(-0.005, 0.007, 1e-4, |y| 0.3 * y);
        let amax = f.max_amplitude();
        assert!((amax - 0.005).abs() < 1e-6, "{amax}");
        let e = equivalent_conicity(&f, &[0.006], ConicityMethod::Harmonic).unwrap_err();
        assert!(e.to_string().contains("too short"), "{e}");
        assert!(
            e.to_string()
                .contains("largest covered amplitude is 5.00 mm"),
            "{e}"
        );
        let g = grid(-0.005, 0.005, 1e-4, |y| 0.3 * y + 0.01);
        let e = equivalent_conicity(&g, &[0.001], ConicityMethod::Harmonic).unwrap_err();
        assert!(e.to_string().contains("no kinematic oscillation"), "{e}");
    }

    #[test]
    fn en15302_files_are_mirrored_into_the_engine_convention() {
        let text = "y_mm,delta_r_mm\n-2,-0.5\n-1,0.2\n0,1.0\n1,1.4\n2,2.0\n";
        let t = Table::parse(Path::new("e.csv"), text).unwrap();
        let en = DeltaRFunction::from_table(&t, DeltaRConvention::En15302).unwrap();
        // EN: at y_EN = +1 (toward the right rail) r_R − r_L = 1.4 → engine y = −1, Δr = −1.4
        assert!((en.value(-1e-3) + 1.4e-3).abs() < 1e-15);
        assert!((en.value(0.0) + 1.0e-3).abs() < 1e-15);
        assert_eq!(en.y()[0], -2e-3);
        let eng = DeltaRFunction::from_table(&t, DeltaRConvention::Engine).unwrap();
        assert!((eng.value(1e-3) - 1.4e-3).abs() < 1e-15);
        // the conicity does not depend on the convention
        let a = equivalent_conicity(&en, &[0.5e-3], ConicityMethod::Harmonic).unwrap()[0];
        let b = equivalent_conicity(&eng, &[0.5e-3], ConicityMethod::Harmonic).unwrap()[0];
        assert!((a.tan_gamma_e - b.tan_gamma_e).abs() < 1e-12);
        assert!((a.y_minus + b.y_plus).abs() < 1e-12);
    }

    #[test]
    fn bad_delta_r_files_name_file_and_line() {
        let t = Table::parse(Path::new("d.csv"), "y_mm,delta_r_mm\n0,0\n1,1\n1,2\n").unwrap();
        let e = DeltaRFunction::from_table(&t, DeltaRConvention::Engine).unwrap_err();
        assert!(e.to_string().starts_with("d.csv:4:1:"), "{e}");
        let t = Table::parse(Path::new("d.csv"), "y,dr\n0,0\n1,1\n2,2\n").unwrap();
        let e = DeltaRFunction::from_table(&t, DeltaRConvention::Engine).unwrap_err();
        assert!(e.to_string().contains("missing column 'y_mm'"), "{e}");
        let t = Table::parse(Path::new("d.csv"), "y_mm,delta_r_mm\n0,0\n1,1\n").unwrap();
        let e = DeltaRFunction::from_table(&t, DeltaRConvention::Engine).unwrap_err();
        assert!(e.to_string().contains("at least 3 rows"), "{e}");
    }
}
