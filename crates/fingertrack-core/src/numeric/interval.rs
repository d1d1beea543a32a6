//! Interval arithmetic with outward rounding: the filter of [`super::filtered_sign`].

use super::Scalar;
use std::ops::{Add, Mul, Neg, Sub};

/// A closed interval `[lo, hi]` of f64 that is certified to contain the exact value of the
/// expression it was computed from. Every operation rounds outward by one ulp (unless the
/// result is provably exact); overflow gives infinite ends and NaN gives an undecided
/// interval, so a wrong sign is never reported.
///
/// # Examples
/// ```
/// use fingertrack_core::numeric::Interval;
/// let x = Interval::point(0.1) * Interval::point(3.0);
/// assert!(x.lo < x.hi); // 0.1*3 is not a float: the exact product is enclosed
/// assert_eq!((x - Interval::point(0.25)).sign(), Some(1));
/// // 0.1*3 - 0.3 is 1.7e-17 exactly; the interval cannot tell, the exact fallback can
/// assert_eq!((x - Interval::point(0.3)).sign(), None);
/// let z = Interval::point(3.0) * Interval::point(4.0) - Interval::point(12.0);
/// assert_eq!(z.sign(), Some(0)); // exact products and sums stay points
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Interval {
    /// The exact float `x` as a point interval.
    #[inline]
    pub fn point(x: f64) -> Self {
        Interval { lo: x, hi: x }
    }

    /// Is this a single exactly known value?
    #[inline]
    pub fn is_point(&self) -> bool {
        self.lo == self.hi
    }

    /// The sign if the interval decides it: `Some(1)` above zero, `Some(-1)` below,
    /// `Some(0)` for the exact point zero, `None` otherwise (contains zero, or NaN).
    #[inline]
    pub fn sign(&self) -> Option<i8> {
        if self.lo > 0.0 {
            Some(1)
        } else if self.hi < 0.0 {
            Some(-1)
        } else if self.lo == 0.0 && self.hi == 0.0 {
            Some(0)
        } else {
            None
        }
    }

    /// Midpoint (an f64 approximation of the value).
    #[inline]
    pub fn mid(&self) -> f64 {
        if self.is_point() {
            self.lo
        } else {
            0.5 * self.lo + 0.5 * self.hi
        }
    }

    /// Square root of a non-negative interval (the negative part is cut off; an interval
    /// entirely below zero gives NaN ends, that is, undecided).
    #[inline]
    pub fn sqrt(self) -> Self {
        if self.hi < 0.0 {
            return Interval {
                lo: f64::NAN,
                hi: f64::NAN,
            };
        }
        let lo = if self.lo <= 0.0 {
            0.0
        } else {
            self.lo.sqrt().next_down().max(0.0)
        };
        let r = self.hi.sqrt();
        if self.is_point() && r * r == self.hi {
            return Interval { lo: r, hi: r };
        }
        Interval {
            lo,
            hi: r.next_up(),
        }
    }

    /// The exact value `v + err` (err the error-free residual) as the tightest interval.
    #[inline]
    fn rounded(v: f64, err: f64) -> Self {
        if err == 0.0 {
            Interval::point(v)
        } else if err > 0.0 {
            Interval {
                lo: v,
                hi: v.next_up(),
            }
        } else {
            Interval {
                lo: v.next_down(),
                hi: v,
            }
        }
    }

    #[inline]
    fn widen(lo: f64, hi: f64) -> Self {
        Interval {
            lo: lo.next_down(),
            hi: hi.next_up(),
        }
    }
}

impl Add for Interval {
    type Output = Interval;
    #[inline]
    fn add(self, o: Interval) -> Interval {
        if self.is_point() && o.is_point() {
            let s = self.lo + o.lo;
            // TwoSum: the rounding error of s, exactly (when no overflow).
            let bb = s - self.lo;
            let err = (self.lo - (s - bb)) + (o.lo - bb);
            if s.is_finite() {
                return Interval::rounded(s, err);
            }
        }
        Interval::widen(self.lo + o.lo, self.hi + o.hi)
    }
}

impl Sub for Interval {
    type Output = Interval;
    #[inline]
    fn sub(self, o: Interval) -> Interval {
        self + (-o)
    }
}

impl Neg for Interval {
    type Output = Interval;
    #[inline]
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

/// Below this magnitude a product's rounding error may itself underflow, so the exactness
/// test of a point product is not trusted there (2^-900).
const TINY: f64 = 1.1830521861667747e-271;

impl Mul for Interval {
    type Output = Interval;
    #[inline]
    fn mul(self, o: Interval) -> Interval {
        if self.is_point() && o.is_point() {
            let p = self.lo * o.lo;
            // exact product test with a fused multiply-add; a tiny nonzero product may
            // have underflowed, so only normal results (or exact zeros) are trusted
            let zero_operand = self.lo == 0.0 || o.lo == 0.0;
            if zero_operand {
                return Interval::point(0.0);
            }
            if p.is_finite() && p.abs() >= TINY {
                return Interval::rounded(p, self.lo.mul_add(o.lo, -p));
            }
        }
        if let Some(r) = self.mul_by_signs(o) {
            return r;
        }
        self.mul_general(o)
    }
}

impl Interval {
    /// The general product: the four end products, their min and max widened (NaN when one
    /// is NaN).
    #[inline]
    fn mul_general(self, o: Interval) -> Interval {
        let a = self.lo * o.lo;
        let b = self.lo * o.hi;
        let c = self.hi * o.lo;
        let d = self.hi * o.hi;
        if a.is_nan() || b.is_nan() || c.is_nan() || d.is_nan() {
            return Interval {
                lo: f64::NAN,
                hi: f64::NAN,
            };
        }
        Interval::widen(a.min(b).min(c).min(d), a.max(b).max(c).max(d))
    }

    /// [`Interval::mul_general`] with two products instead of four when both intervals have
    /// finite ends and each lies on one side of 0 (the usual case), else `None`. The same
    /// result: with finite ends no product is NaN; on each sign case the exact minimum and
    /// maximum of `x y` over the box are the two products taken here, and rounding to
    /// nearest is monotone, so the rounded products keep that order (the sign of a zero end
    /// does not matter: `next_down` and `next_up` of `+0` and `-0` are equal).
    #[inline]
    fn mul_by_signs(self, o: Interval) -> Option<Interval> {
        let (a0, a1, b0, b1) = (self.lo, self.hi, o.lo, o.hi);
        if !(a0.is_finite() && a1.is_finite() && b0.is_finite() && b1.is_finite()) {
            return None;
        }
        let (lo, hi) = if a0 >= 0.0 && b0 >= 0.0 {
            (a0 * b0, a1 * b1)
        } else if a1 <= 0.0 && b1 <= 0.0 {
            (a1 * b1, a0 * b0)
        } else if a0 >= 0.0 && b1 <= 0.0 {
            (a1 * b0, a0 * b1)
        } else if a1 <= 0.0 && b0 >= 0.0 {
            (a0 * b1, a1 * b0)
        } else {
            return None;
        };
        Some(Interval::widen(lo, hi))
    }
}

impl Scalar for Interval {
    #[inline]
    fn from_f64(x: f64) -> Self {
        Interval::point(x)
    }
    #[inline]
    fn from_i64(x: i64) -> Self {
        // exact for |x| < 2^53, which is all the core ever uses
        Interval::point(x as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encloses_inexact_products() {
        let x = Interval::point(0.1) * Interval::point(0.1);
        assert!(x.lo < x.hi);
        assert!(x.lo <= 0.010000000000000002 && x.hi >= 0.010000000000000002);
    }

    #[test]
    fn overflow_is_undecided_not_wrong() {
        let x = Interval::point(1e300) * Interval::point(1e300)
            - Interval::point(1e300) * Interval::point(1e300);
        assert_eq!(x.sign(), None);
    }

    #[test]
    fn underflow_is_enclosed() {
        // 1e-400 underflows to 0 in f64: the interval must not claim zero
        let x = Interval::point(1e-200) * Interval::point(1e-200);
        assert_eq!(x.sign(), None);
        assert!(x.lo <= 0.0 && x.hi > 0.0);
    }

    /// The sign-case product equals the four-product one bit for bit on random intervals
    /// of every sign pattern (zeros of both signs, ties, huge ends that overflow, tiny ends
    /// that underflow, infinities and NaN go to the general product).
    #[test]
    fn sign_case_products_equal_the_general_ones() {
        let mut r = crate::random::SplitMix64::new(41);
        let special = [
            0.0, -0.0, 1.0, -1.0, 1e300, -1e300, 1e-300, -1e-300, 5e-324, -5e-324,
        ];
        let pick = |r: &mut crate::random::SplitMix64| -> f64 {
            if r.below(4) == 0 {
                special[r.below(special.len() as u64) as usize]
            } else {
                let m = (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
                let e = r.below(80) as i32 - 40;
                let x = m * 2f64.powi(e);
                if r.coin() {
                    x
                } else {
                    -x
                }
            }
        };
        let mut fast = 0;
        for _ in 0..200_000 {
            let (x0, x1, y0, y1) = (pick(&mut r), pick(&mut r), pick(&mut r), pick(&mut r));
            let a = Interval {
                lo: x0.min(x1),
                hi: x0.max(x1),
            };
            let b = Interval {
                lo: y0.min(y1),
                hi: y0.max(y1),
            };
            let want = a.mul_general(b);
            if let Some(got) = a.mul_by_signs(b) {
                fast += 1;
                assert_eq!(got.lo.to_bits(), want.lo.to_bits(), "{a:?} {b:?}");
                assert_eq!(got.hi.to_bits(), want.hi.to_bits(), "{a:?} {b:?}");
            }
            let full = a * b;
            let same = |p: f64, q: f64| p.to_bits() == q.to_bits() || (p.is_nan() && q.is_nan());
            if !(a.is_point() && b.is_point()) {
                assert!(same(full.lo, want.lo) && same(full.hi, want.hi));
            }
        }
        assert!(fast > 50_000, "{fast}");
    }

    #[test]
    fn sqrt_point() {
        assert_eq!(Interval::point(4.0).sqrt(), Interval::point(2.0));
        let s = Interval::point(2.0).sqrt();
        assert!(s.lo < std::f64::consts::SQRT_2 && s.hi > std::f64::consts::SQRT_2 - 1e-15);
    }
}
