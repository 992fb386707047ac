//! Two `f64` lanes, one per wheel of a wheelset (left, right), for the hand-derived kernel:
//! both contacts run through the same formulas, so each operation works on both lanes at
//! once, which the compiler turns into one two-wide SIMD instruction (SSE2 on x86-64, NEON
//! on AArch64) without any target-specific code.
//!
//! Branches become selects: [`Pair::gt`] and friends give a [`Mask`] of all-ones or
//! all-zero bit patterns, and [`Mask::select`] picks each lane's value by bit operations, so
//! a lane's NaN or infinity in a branch not taken never reaches the other lane or the result.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Two `f64` lanes (left wheel, right wheel).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(16))]
pub(super) struct Pair(pub(super) [f64; 2]);

/// Per-lane truth, as all-ones or all-zero bit patterns (what SIMD comparisons give).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C, align(16))]
pub(super) struct Mask([u64; 2]);

impl Pair {
    #[inline]
    pub(super) const fn new(left: f64, right: f64) -> Self {
        Self([left, right])
    }

    /// The same value in both lanes.
    #[inline]
    pub(super) const fn splat(v: f64) -> Self {
        Self([v, v])
    }

    /// Lane `i` (0 left, 1 right).
    #[inline]
    pub(super) fn lane(self, i: usize) -> f64 {
        self.0[i]
    }

    /// The sum of both lanes.
    #[inline]
    pub(super) fn sum(self) -> f64 {
        self.0[0] + self.0[1]
    }

    #[inline]
    pub(super) fn sqrt(self) -> Self {
        Self(self.0.map(f64::sqrt))
    }

    #[inline]
    fn compare(self, o: Self, f: impl Fn(f64, f64) -> bool) -> Mask {
        Mask([0, 1].map(|i| if f(self.0[i], o.0[i]) { !0 } else { 0 }))
    }

    /// Per lane `self > o` (false for NaN).
    #[inline]
    pub(super) fn gt(self, o: Self) -> Mask {
        self.compare(o, |a, b| a > b)
    }

    /// Per lane `self <= o` (false for NaN).
    #[inline]
    pub(super) fn le(self, o: Self) -> Mask {
        self.compare(o, |a, b| a <= b)
    }
}

impl Mask {
    /// Every lane true or every lane false.
    #[inline]
    pub(super) const fn splat(b: bool) -> Self {
        let v = if b { !0 } else { 0 };
        Self([v, v])
    }

    #[inline]
    pub(super) fn and(self, o: Self) -> Self {
        Self([self.0[0] & o.0[0], self.0[1] & o.0[1]])
    }

    #[inline]
    pub(super) fn not(self) -> Self {
        Self([!self.0[0], !self.0[1]])
    }

    /// Per lane `a` where true, `b` where false.
    #[inline]
    pub(super) fn select(self, a: Pair, b: Pair) -> Pair {
        Pair([0, 1].map(|i| {
            f64::from_bits((a.0[i].to_bits() & self.0[i]) | (b.0[i].to_bits() & !self.0[i]))
        }))
    }

    /// Per lane `a` where true, zero where false.
    #[inline]
    pub(super) fn or_zero(self, a: Pair) -> Pair {
        Pair([0, 1].map(|i| f64::from_bits(a.0[i].to_bits() & self.0[i])))
    }
}

macro_rules! lane_op {
    ($trait:ident, $f:ident, $op:tt) => {
        impl $trait for Pair {
            type Output = Pair;
            #[inline]
            fn $f(self, o: Pair) -> Pair {
                Pair([self.0[0] $op o.0[0], self.0[1] $op o.0[1]])
            }
        }
        impl $trait<f64> for Pair {
            type Output = Pair;
            #[inline]
            fn $f(self, o: f64) -> Pair {
                Pair([self.0[0] $op o, self.0[1] $op o])
            }
        }
        impl $trait<Pair> for f64 {
            type Output = Pair;
            #[inline]
            fn $f(self, o: Pair) -> Pair {
                Pair([self $op o.0[0], self $op o.0[1]])
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for Pair {
    type Output = Pair;
    #[inline]
    fn neg(self) -> Pair {
        Pair([-self.0[0], -self.0[1]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_and_select_each_on_its_own() {
        let a = Pair::new(2.0, -3.0);
        let b = Pair::splat(4.0);
        assert_eq!(a * b + 1.0, Pair::new(9.0, -11.0));
        assert_eq!(1.0 - a / b, Pair::new(0.5, 1.75));
        assert_eq!((-a).sum(), 1.0);
        // a NaN or infinity in the lane not selected stays out of the result
        let bad = Pair::new(f64::NAN, f64::INFINITY);
        let m = a.gt(Pair::splat(0.0));
        assert_eq!(m.select(a, bad).lane(0), 2.0);
        assert!(m.select(bad, a).lane(0).is_nan());
        assert_eq!(m.select(bad, a).lane(1), -3.0);
        assert_eq!(m.or_zero(Pair::new(7.0, f64::NAN)), Pair::new(7.0, 0.0));
        assert_eq!(m.not().or_zero(a), Pair::new(0.0, -3.0));
        assert_eq!(m.and(Mask::splat(false)), Mask::splat(false));
        // comparisons with NaN are false
        assert_eq!(Pair::splat(f64::NAN).le(b), Mask::splat(false));
        assert_eq!(
            Pair::new(4.0, 5.0).le(b),
            Pair::new(1.0, 0.0).gt(Pair::splat(0.5))
        );
        assert_eq!(Pair::new(0.0, 9.0).sqrt(), Pair::new(0.0, 3.0));
    }
}
