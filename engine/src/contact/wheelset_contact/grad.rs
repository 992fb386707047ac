//! The generic kernel's scalar: [`KernelScalar`], for plain values (`f64`) and for values
//! with their gradient ([`Grad`]).
//!
//! Why not num-dual, which differentiates the sub-functions (`adapters`): its
//! `DualSVec64<N>` holds the gradient as an optional nalgebra vector (`Derivative` is an
//! `Option`), so every operation branches on the derivative being present and goes through
//! nalgebra's generic arithmetic. In the kernel every quantity carries a gradient; a bare
//! `[f64; N]` makes each operation a short branch-free loop that the compiler vectorises.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// A scalar the kernel computes with: `f64` for values, [`Grad`] for values with their
/// gradient over the kernel's inputs.
pub trait KernelScalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Mul<f64, Output = Self>
    + AddAssign
{
    const DERIVATIVES: bool;
    fn constant(v: f64) -> Self;
    fn re(&self) -> f64;
    fn sqrt(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    fn powf(self, p: f64) -> Self;
    /// The scalar of a quantity with value `v` and partials `grad` with respect to `args`
    /// (the chain rule through a sub-function evaluated on its own inputs).
    fn lift(v: f64, grad: &[f64], args: &[Self]) -> Self;
}

impl KernelScalar for f64 {
    const DERIVATIVES: bool = false;
    #[inline]
    fn constant(v: f64) -> Self {
        v
    }
    #[inline]
    fn re(&self) -> f64 {
        *self
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        f64::powf(self, p)
    }
    #[inline]
    fn lift(v: f64, _: &[f64], _: &[Self]) -> Self {
        v
    }
}

/// A value with its gradient over `N` of the kernel's [`input`]s, those that are not
/// constant in the model (forward mode, dense: the kernel's quantities depend on most of
/// them, and a fixed array keeps every operation a short loop the compiler vectorises).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grad<const N: usize> {
    pub v: f64,
    pub d: [f64; N],
}

impl<const N: usize> Grad<N> {
    /// The `i`-th varying input with value `v`.
    pub(super) fn seed(v: f64, i: usize) -> Self {
        let mut d = [0.0; N];
        d[i] = 1.0;
        Self { v, d }
    }
    #[inline]
    fn chain(self, v: f64, dv: f64) -> Self {
        Self {
            v,
            d: self.d.map(|x| x * dv),
        }
    }
}

impl<const N: usize> Add for Grad<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            d: std::array::from_fn(|k| self.d[k] + o.d[k]),
        }
    }
}
impl<const N: usize> Sub for Grad<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            d: std::array::from_fn(|k| self.d[k] - o.d[k]),
        }
    }
}
// the product rule adds
#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Mul for Grad<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self {
            v: self.v * o.v,
            d: std::array::from_fn(|k| self.d[k] * o.v + self.v * o.d[k]),
        }
    }
}
impl<const N: usize> Div for Grad<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let v = self.v * inv;
        Self {
            v,
            d: std::array::from_fn(|k| (self.d[k] - v * o.d[k]) * inv),
        }
    }
}
impl<const N: usize> Neg for Grad<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
impl<const N: usize> Add<f64> for Grad<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: f64) -> Self {
        Self {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl<const N: usize> Mul<f64> for Grad<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        Self {
            v: self.v * o,
            d: self.d.map(|x| x * o),
        }
    }
}
impl<const N: usize> AddAssign for Grad<N> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<const N: usize> KernelScalar for Grad<N> {
    const DERIVATIVES: bool = true;
    #[inline]
    fn constant(v: f64) -> Self {
        Self { v, d: [0.0; N] }
    }
    #[inline]
    fn re(&self) -> f64 {
        self.v
    }
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        let r = self.v.powf(p);
        self.chain(r, p * self.v.powf(p - 1.0))
    }
    #[inline]
    fn lift(v: f64, grad: &[f64], args: &[Self]) -> Self {
        let mut d = [0.0; N];
        for (g, a) in grad.iter().zip(args) {
            for k in 0..N {
                d[k] += g * a.d[k];
            }
        }
        Self { v, d }
    }
}
