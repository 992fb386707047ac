//! One-dimensional interpolation on sorted abscissae: piecewise linear and natural cubic
//! spline, each evaluated with its first and second derivative.
//!
//! This is the engine's one interpolator for tabulated functions of one variable (track
//! inputs along the distance, contact tables along the lateral shift, spectra tables).
//! Evaluation allocates nothing; on uniform grids the interval is found in O(1) from the
//! abscissa, otherwise by bisection (O(log n)).
//!
//! It does not smooth, fit or extrapolate beyond the rule chosen with [`Extrapolation`], and
//! it knows nothing about what the abscissa means. Construction errors are
//! [`InterpError`]s carrying the offending index, so a reader can point at the right line.

use std::fmt;

/// A value with its first and second derivative with respect to the abscissa.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    pub value: f64,
    pub d1: f64,
    pub d2: f64,
}

impl Sample {
    pub const ZERO: Sample = Sample {
        value: 0.0,
        d1: 0.0,
        d2: 0.0,
    };
}

/// The interpolation rule between the nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Piecewise linear: C0; the second derivative is zero inside each interval.
    Linear,
    /// Natural cubic spline (zero second derivative at both ends): C2.
    /// Construction per de Boor, *A Practical Guide to Splines* (1978), ch. IV.
    CubicSpline,
}

/// What evaluation returns outside `[x_first, x_last]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Extrapolation {
    /// Hold the end value; derivatives are zero outside.
    #[default]
    Constant,
    /// Continue along the end tangent; the second derivative is zero outside.
    Linear,
}

/// Why a table cannot be interpolated.
#[derive(Debug, Clone, PartialEq)]
pub enum InterpError {
    /// Abscissae and ordinates differ in length.
    LengthMismatch { x: usize, y: usize },
    /// Fewer than two nodes.
    TooFewPoints(usize),
    /// `x[index]` is not strictly greater than `x[index - 1]`.
    NotIncreasing { index: usize, prev: f64, this: f64 },
    /// A NaN or infinite value at `index` (abscissa or ordinate).
    NonFinite { index: usize },
}

impl fmt::Display for InterpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InterpError::LengthMismatch { x, y } => {
                write!(f, "{x} abscissae but {y} ordinates")
            }
            InterpError::TooFewPoints(n) => {
                write!(f, "interpolation needs at least 2 points, got {n}")
            }
            InterpError::NotIncreasing { prev, this, .. } => {
                write!(f, "abscissae must increase strictly: {this} follows {prev}")
            }
            InterpError::NonFinite { .. } => write!(f, "value is not a finite number"),
        }
    }
}

impl std::error::Error for InterpError {}

/// A tabulated function of one variable.
#[derive(Debug, Clone)]
pub struct Interp1 {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the nodes (cubic spline only; zeros for linear).
    m: Vec<f64>,
    method: Method,
    extrapolation: Extrapolation,
    /// `(x0, 1/dx)` when the nodes are equally spaced (to 1e-9 of the step).
    uniform: Option<(f64, f64)>,
}

/// Relative tolerance on the node positions for the uniform fast path.
const UNIFORM_TOL: f64 = 1e-9;

impl Interp1 {
    /// A piecewise-linear interpolant.
    pub fn linear(x: Vec<f64>, y: Vec<f64>) -> Result<Self, InterpError> {
        Self::new(x, y, Method::Linear)
    }

    /// A natural cubic spline.
    pub fn cubic_spline(x: Vec<f64>, y: Vec<f64>) -> Result<Self, InterpError> {
        Self::new(x, y, Method::CubicSpline)
    }

    /// An interpolant on equally spaced nodes `x0 + i·dx`.
    pub fn uniform(x0: f64, dx: f64, y: Vec<f64>, method: Method) -> Result<Self, InterpError> {
        let x = (0..y.len()).map(|i| x0 + dx * i as f64).collect();
        Self::new(x, y, method)
    }

    /// Check the table and build the interpolant.
    pub fn new(x: Vec<f64>, y: Vec<f64>, method: Method) -> Result<Self, InterpError> {
        if x.len() != y.len() {
            return Err(InterpError::LengthMismatch {
                x: x.len(),
                y: y.len(),
            });
        }
        if x.len() < 2 {
            return Err(InterpError::TooFewPoints(x.len()));
        }
        for (i, (&xi, &yi)) in x.iter().zip(&y).enumerate() {
            if !xi.is_finite() || !yi.is_finite() {
                return Err(InterpError::NonFinite { index: i });
            }
            if i > 0 && xi <= x[i - 1] {
                return Err(InterpError::NotIncreasing {
                    index: i,
                    prev: x[i - 1],
                    this: xi,
                });
            }
        }
        let n = x.len();
        let dx = (x[n - 1] - x[0]) / (n - 1) as f64;
        let is_uniform = x
            .iter()
            .enumerate()
            .all(|(i, &xi)| (xi - (x[0] + dx * i as f64)).abs() <= UNIFORM_TOL * dx);
        let uniform = is_uniform.then_some((x[0], 1.0 / dx));
        let m = match method {
            Method::Linear => vec![0.0; n],
            Method::CubicSpline => natural_spline_moments(&x, &y),
        };
        Ok(Self {
            x,
            y,
            m,
            method,
            extrapolation: Extrapolation::Constant,
            uniform,
        })
    }

    /// Choose the behaviour outside the nodes (default [`Extrapolation::Constant`]).
    pub fn with_extrapolation(mut self, e: Extrapolation) -> Self {
        self.extrapolation = e;
        self
    }

    pub fn method(&self) -> Method {
        self.method
    }
    pub fn x(&self) -> &[f64] {
        &self.x
    }
    pub fn y(&self) -> &[f64] {
        &self.y
    }
    /// `(x_first, x_last)`.
    pub fn domain(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }
    /// Whether the O(1) uniform-grid lookup is used.
    pub fn is_uniform(&self) -> bool {
        self.uniform.is_some()
    }

    /// Index `i` of the interval `[x_i, x_{i+1}]` holding `t` (clamped to the end intervals).
    #[inline]
    pub fn interval(&self, t: f64) -> usize {
        let last = self.x.len() - 2;
        if let Some((x0, inv_dx)) = self.uniform {
            // truncated below (guess > 0): the floor without a libm call
            let guess = (t - x0) * inv_dx;
            let mut i = if guess <= 0.0 {
                0
            } else {
                (guess as usize).min(last)
            };
            // One step of correction against the stored nodes (rounding in x0 + i·dx).
            if i > 0 && t < self.x[i] {
                i -= 1;
            } else if i < last && t >= self.x[i + 1] {
                i += 1;
            }
            i
        } else {
            // First node strictly greater than t, minus one.
            let k = self.x.partition_point(|&xi| xi <= t);
            k.saturating_sub(1).min(last)
        }
    }

    /// Value, first and second derivative at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> Sample {
        let (a, b) = self.domain();
        if t < a || t > b {
            return self.extrapolate(t, if t < a { 0 } else { self.x.len() - 1 });
        }
        self.eval_in(self.interval(t), t)
    }

    /// The value only.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).value
    }

    fn extrapolate(&self, t: f64, end: usize) -> Sample {
        match self.extrapolation {
            Extrapolation::Constant => Sample {
                value: self.y[end],
                d1: 0.0,
                d2: 0.0,
            },
            Extrapolation::Linear => {
                let i = if end == 0 { 0 } else { end - 1 };
                let s = self.eval_in(i, self.x[end]);
                Sample {
                    value: s.value + s.d1 * (t - self.x[end]),
                    d1: s.d1,
                    d2: 0.0,
                }
            }
        }
    }

    /// Evaluate on interval `i` (from [`Interp1::interval`]) without looking it up again:
    /// several tables on the same nodes share one lookup. `t` outside the interval extends
    /// its cubic (or line).
    #[inline]
    pub fn eval_in(&self, i: usize, t: f64) -> Sample {
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let h = x1 - x0;
        match self.method {
            Method::Linear => Sample {
                value: y0 + (y1 - y0) * (t - x0) / h,
                d1: (y1 - y0) / h,
                d2: 0.0,
            },
            Method::CubicSpline => {
                // Moment form of the cubic on one interval (de Boor ch. IV, eq. (13)–(14)).
                let (m0, m1) = (self.m[i], self.m[i + 1]);
                let a = (x1 - t) / h;
                let b = (t - x0) / h;
                let value =
                    a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
                let d1 =
                    (y1 - y0) / h + ((3.0 * b * b - 1.0) * m1 - (3.0 * a * a - 1.0) * m0) * h / 6.0;
                let d2 = a * m0 + b * m1;
                Sample { value, d1, d2 }
            }
        }
    }
}

/// Second derivatives of the natural cubic spline through `(x, y)` (tridiagonal system solved
/// by the Thomas algorithm; diagonally dominant, so no pivoting is needed).
fn natural_spline_moments(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    // Interior equations: h_{i-1} M_{i-1} + 2(h_{i-1}+h_i) M_i + h_i M_{i+1} = 6 (slope_i - slope_{i-1}).
    let mut c_prime = vec![0.0; n];
    let mut d_prime = vec![0.0; n];
    for i in 1..n - 1 {
        let h0 = x[i] - x[i - 1];
        let h1 = x[i + 1] - x[i];
        let rhs = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        let diag = 2.0 * (h0 + h1) - h0 * c_prime[i - 1];
        c_prime[i] = h1 / diag;
        d_prime[i] = (rhs - h0 * d_prime[i - 1]) / diag;
    }
    for i in (1..n - 1).rev() {
        m[i] = d_prime[i] - c_prime[i] * m[i + 1];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_reproduces_a_line_with_its_slope() {
        let f = Interp1::linear(vec![0.0, 1.0, 3.0], vec![1.0, 3.0, 7.0]).unwrap();
        let s = f.eval(2.0);
        assert_eq!(s.value, 5.0);
        assert_eq!(s.d1, 2.0);
        assert_eq!(s.d2, 0.0);
        assert!(!f.is_uniform());
    }

    #[test]
    fn natural_spline_reproduces_a_cubic_free_of_end_curvature_exactly_where_it_should() {
        // A natural spline reproduces any straight line exactly, with zero curvature.
        let x: Vec<f64> = (0..11).map(|i| f64::from(i) * 0.3).collect();
        let y: Vec<f64> = x.iter().map(|t| 2.0 - 0.5 * t).collect();
        let f = Interp1::cubic_spline(x, y).unwrap();
        let s = f.eval(1.234);
        assert!((s.value - (2.0 - 0.5 * 1.234)).abs() < 1e-14);
        assert!((s.d1 + 0.5).abs() < 1e-13);
        assert!(s.d2.abs() < 1e-12);
    }

    #[test]
    fn spline_of_a_sine_converges_at_fourth_order_with_derivatives() {
        // Interior error of a cubic spline is O(h^4) in value, O(h^3) in d1, O(h^2) in d2
        // (de Boor ch. IV); check against sin on a fine uniform grid away from the ends.
        let err = |n: usize| {
            let x0 = 0.0;
            let dx = 10.0 / n as f64;
            let y: Vec<f64> = (0..=n).map(|i| (x0 + dx * i as f64).sin()).collect();
            let f = Interp1::uniform(x0, dx, y, Method::CubicSpline).unwrap();
            assert!(f.is_uniform());
            let mut e = [0.0f64; 3];
            for k in 0..1000 {
                let t = 3.0 + 4.0 * f64::from(k) / 1000.0;
                let s = f.eval(t);
                e[0] = e[0].max((s.value - t.sin()).abs());
                e[1] = e[1].max((s.d1 - t.cos()).abs());
                e[2] = e[2].max((s.d2 + t.sin()).abs());
            }
            e
        };
        let (a, b) = (err(100), err(200));
        assert!(a[0] / b[0] > 12.0, "value order: {a:?} {b:?}");
        assert!(a[1] / b[1] > 6.0, "d1 order: {a:?} {b:?}");
        assert!(a[2] / b[2] > 3.0, "d2 order: {a:?} {b:?}");
        // Hall & Meyer (1976), J. Approx. Theory 16, 105-122: optimal bounds for the cubic
        // spline interpolant with |f^(4)| <= 1 are 5/384 h^4, h^3/24 and 3/8 h^2 (h = 0.05).
        let h: f64 = 0.05;
        assert!(b[0] < 5.0 / 384.0 * h.powi(4), "{b:?}");
        assert!(b[1] < h.powi(3) / 24.0, "{b:?}");
        assert!(b[2] < 3.0 / 8.0 * h * h, "{b:?}");
    }

    #[test]
    fn uniform_lookup_matches_bisection_at_and_between_nodes() {
        let x0 = 53_250.0;
        let dx = 0.25;
        let y: Vec<f64> = (0..400).map(|i| (f64::from(i) * 0.1).cos()).collect();
        let fu = Interp1::uniform(x0, dx, y.clone(), Method::CubicSpline).unwrap();
        // Same nodes, one nudged by far more than the tolerance: bisection path.
        let mut xs: Vec<f64> = fu.x().to_vec();
        xs[200] += 1e-6;
        let fb = Interp1::cubic_spline(xs.clone(), y).unwrap();
        assert!(fu.is_uniform() && !fb.is_uniform());
        for (k, &xk) in fu.x().iter().enumerate().take(399) {
            assert_eq!(fu.interval(xk), k);
            assert_eq!(fb.interval(xs[k]), k);
            let mid = xk + 0.1;
            assert_eq!(fu.interval(mid), k);
        }
        assert_eq!(fu.interval(x0 - 5.0), 0);
        assert_eq!(fu.interval(x0 + 1e6), 398);
    }

    #[test]
    fn extrapolation_rules() {
        let f = Interp1::linear(vec![0.0, 1.0], vec![0.0, 2.0]).unwrap();
        assert_eq!(
            f.eval(3.0),
            Sample {
                value: 2.0,
                d1: 0.0,
                d2: 0.0
            }
        );
        let g = f.with_extrapolation(Extrapolation::Linear);
        assert_eq!(g.eval(3.0).value, 6.0);
        assert_eq!(g.eval(-1.0).value, -2.0);
    }

    #[test]
    fn unsorted_and_bad_tables_are_clear_errors() {
        let e = Interp1::linear(vec![0.0, 2.0, 1.0], vec![0.0; 3]).unwrap_err();
        assert_eq!(
            e,
            InterpError::NotIncreasing {
                index: 2,
                prev: 2.0,
                this: 1.0
            }
        );
        assert_eq!(
            e.to_string(),
            "abscissae must increase strictly: 1 follows 2"
        );
        assert!(matches!(
            Interp1::linear(vec![0.0, 0.0], vec![0.0; 2]),
            Err(InterpError::NotIncreasing { index: 1, .. })
        ));
        assert!(matches!(
            Interp1::linear(vec![0.0], vec![0.0]),
            Err(InterpError::TooFewPoints(1))
        ));
        assert!(matches!(
            Interp1::linear(vec![0.0, 1.0], vec![0.0]),
            Err(InterpError::LengthMismatch { .. })
        ));
        assert!(matches!(
            Interp1::linear(vec![0.0, 1.0], vec![0.0, f64::NAN]),
            Err(InterpError::NonFinite { index: 1 })
        ));
    }
}
