//! Piecewise-linear tables: force–deflection curves of bump stops and similar data.
//!
//! Outside the tabulated range the table extrapolates linearly with the end segments'
//! slopes (a bump stop keeps stiffening at its last rate), or holds the end value when built
//! with [`PiecewiseLinear::clamped`]. The integral from 0 is exact (trapezoids), so elements
//! built on a table report an exact potential energy.

use super::graph::{TableFn, TableKind};

/// A piecewise-linear function through points with strictly increasing abscissae.
#[derive(Debug, Clone)]
pub struct PiecewiseLinear {
    name: String,
    x: Vec<f64>,
    y: Vec<f64>,
    /// Hold end values outside the range instead of extrapolating.
    clamp: bool,
}

impl PiecewiseLinear {
    /// Build from points; `x` must be strictly increasing with at least two points (checked
    /// by the caller, which reports the model-file location).
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        assert!(x.len() >= 2 && x.len() == y.len(), "table needs ≥ 2 points");
        assert!(
            x.windows(2).all(|w| w[1] > w[0]),
            "table abscissae must increase"
        );
        Self {
            name: name.into(),
            x,
            y,
            clamp: false,
        }
    }

    pub fn clamped(mut self) -> Self {
        self.clamp = true;
        self
    }

    /// The table's points (x, y).
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.x.iter().copied().zip(self.y.iter().copied())
    }

    /// Segment index k with x[k] <= x < x[k+1] (clamped to the end segments).
    fn segment(&self, x: f64) -> usize {
        let n = self.x.len();
        match self.x.partition_point(|&xi| xi <= x) {
            0 => 0,
            k if k >= n => n - 2,
            k => k - 1,
        }
    }

    fn slope(&self, k: usize) -> f64 {
        (self.y[k + 1] - self.y[k]) / (self.x[k + 1] - self.x[k])
    }

    fn value(&self, x: f64) -> f64 {
        let n = self.x.len();
        if self.clamp {
            if x <= self.x[0] {
                return self.y[0];
            }
            if x >= self.x[n - 1] {
                return self.y[n - 1];
            }
        }
        let k = self.segment(x);
        self.y[k] + self.slope(k) * (x - self.x[k])
    }

    fn d1(&self, x: f64) -> f64 {
        let n = self.x.len();
        if self.clamp && (x < self.x[0] || x > self.x[n - 1]) {
            return 0.0;
        }
        self.slope(self.segment(x))
    }

    /// ∫_a^b of the function, exact for the piecewise-linear shape.
    fn integral_between(&self, a: f64, b: f64) -> f64 {
        if b < a {
            return -self.integral_between(b, a);
        }
        // break points inside (a, b), plus the ends
        let mut pts = vec![a];
        pts.extend(self.x.iter().copied().filter(|&xi| xi > a && xi < b));
        pts.push(b);
        pts.windows(2)
            .map(|w| 0.5 * (self.value(w[0]) + self.value(w[1])) * (w[1] - w[0]))
            .sum()
    }
}

impl TableFn for PiecewiseLinear {
    fn name(&self) -> &str {
        &self.name
    }
    fn eval(&self, x: f64, kind: TableKind) -> f64 {
        match kind {
            TableKind::Value => self.value(x),
            TableKind::D1 => self.d1(x),
            TableKind::D2 | TableKind::D3 => 0.0,
            TableKind::Integral => self.integral_between(0.0, x),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_extrapolates_and_integrates() {
        let t = PiecewiseLinear::new("t", vec![0.0, 1.0, 3.0], vec![0.0, 2.0, 4.0]);
        assert_eq!(t.eval(0.5, TableKind::Value), 1.0);
        assert_eq!(t.eval(2.0, TableKind::Value), 3.0);
        assert_eq!(t.eval(4.0, TableKind::Value), 5.0);
        assert_eq!(t.eval(-1.0, TableKind::Value), -2.0);
        assert_eq!(t.eval(2.0, TableKind::D1), 1.0);
        // ∫0^3 = 1 (first segment) + (2 + 4)/2 · 2 = 7
        assert!((t.eval(3.0, TableKind::Integral) - 7.0).abs() < 1e-14);
        assert!((t.eval(-1.0, TableKind::Integral) - 1.0).abs() < 1e-14);
        let c = t.clone().clamped();
        assert_eq!(c.eval(5.0, TableKind::Value), 4.0);
        assert_eq!(c.eval(5.0, TableKind::D1), 0.0);
    }
}
