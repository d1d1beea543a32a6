//! Double-double numbers with a certified running error bound (internal): the fast path of
//! the precise metric values of the cycle certificates ([`crate::cycle`]).
//!
//! A [`Dd`] is an unevaluated sum `hi + lo` of two f64 (`hi = RN(hi + lo)`) and a bound
//! `err` with `|x - (hi + lo)| <= err` for the exact real `x` it stands for. Every operation
//! computes its result with error-free transformations (`two_sum`, `two_prod` through
//! [`f64::mul_add`]) and a few plain f64 operations, and adds to the propagated bound a bound
//! of its own rounding errors computed from the magnitudes it has just produced (a running
//! error analysis), so no a-priori constant of the literature is needed.
//!
//! # The error model, and why each bound holds
//! Let `u = 2^-53`. For round-to-nearest f64 operations without underflow or overflow,
//! `|RN(a op b) - (a op b)| <= u |RN(a op b)|` (the error is at most half an ulp of the
//! result). `two_sum(a, b)` returns `(s, t)` with `s + t = a + b` exactly (Knuth; no
//! condition but finiteness); `two_prod(a, b)` returns `(p, e)` with `p + e = ab` exactly
//! when `|ab| >= 2^-969` (the residual of an FMA is representable above the underflow
//! threshold; Boldo and Muller). Underflow adds at most `2^-1074` absolute per operation;
//! every bound below adds [`ETA`] `= 2^-990` per operation, which covers all of those (an
//! operation has fewer than 16 roundings).
//!
//! To stay inside that model, every result's `hi` must be 0 or of magnitude in
//! `[2^-400, 2^400]`, and every bound finite; otherwise the result is *poisoned*
//! (`err = inf`) and stays so: callers then take their exact path. (Products of two such
//! `hi` are then at least `2^-800`, so `two_prod` is exact where it is used.)
//!
//! Bounds are sums and products of non-negative f64 terms. Evaluating such an expression
//! with `k` roundings gives at least `(1 - u)^k` times its exact value; every bound is
//! therefore multiplied by [`UP`] `= 1 + 2^-48` (rounded, still at least `1 + 31u`), which
//! covers `k <= 30`; every expression below has fewer. The two subtractions in bounds (the
//! lower bounds of `|y|` in a division and of `sqrt(x)` in a square root) are made lower
//! bounds by rounding their subtrahends up and the difference down ([`DOWN`]).
//!
//! The operation-specific arguments are given at each operation.

use super::radical::Field;
use super::Scalar;
use std::ops::{Add, Mul, Neg, Sub};

/// `u = 2^-53`, the unit roundoff of f64.
const U: f64 = f64::EPSILON / 2.0;
/// Absolute allowance per operation for underflow (see the module documentation).
const ETA: f64 = 9.556619453472961e-299; // 2^-990
/// Upward safety factor of computed bounds, `1 + 2^-48`.
const UP: f64 = 1.0 + 1.0 / 281_474_976_710_656.0;
/// Downward factor of computed lower bounds, `1 - 2^-48`.
const DOWN: f64 = 1.0 - 1.0 / 281_474_976_710_656.0;
/// Smallest allowed nonzero `|hi|`, `2^-400`.
const MIN_HI: f64 = 3.8725919148493183e-121;
/// Largest allowed `|hi|`, `2^400`.
const MAX_HI: f64 = 2.5822498780869086e120;

/// A double-double value with a certified absolute error bound (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dd {
    /// `RN(hi + lo)`.
    pub(crate) hi: f64,
    /// The low part.
    pub(crate) lo: f64,
    /// `|exact - (hi + lo)| <= err`; infinite when poisoned.
    pub(crate) err: f64,
}

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

const POISON: Dd = Dd {
    hi: 0.0,
    lo: 0.0,
    err: f64::INFINITY,
};

impl Dd {
    /// The checked constructor: poisoned outside the model's range.
    #[inline]
    fn make(hi: f64, lo: f64, err: f64) -> Dd {
        let a = hi.abs();
        if err.is_finite() && (hi == 0.0 || (MIN_HI..=MAX_HI).contains(&a)) && lo.is_finite() {
            Dd { hi, lo, err }
        } else {
            POISON
        }
    }

    /// Is the bound valid (not poisoned)?
    #[inline]
    pub(crate) fn valid(&self) -> bool {
        self.err.is_finite()
    }

    /// `|hi| + |lo|`, rounded up (an upper bound of the magnitude of `hi + lo`).
    #[inline]
    fn mag(&self) -> f64 {
        (self.hi.abs() + self.lo.abs()) * UP
    }

    /// The square root of a value whose exact value is non-negative.
    ///
    /// With `s = RN(sqrt(hi))`, `R = X - s^2` (`X = hi + lo`) is computed as
    /// `r3 = ((hi - p) - pe) + lo` from `two_prod(s, s) = (p, pe)`, with
    /// `|R - r3| <= dr = u (|r1| + |r2| + |r3|) + ETA`. Then
    /// `sqrt(X) = s + R / (sqrt(X) + s)`, and with `c = RN(r3 / (2s))`:
    /// `|R/(sqrt X + s) - c| <= dr/s + |r3| |sqrt X - s| / (2s (sqrt X + s)) + u|c| + ETA`,
    /// where `|sqrt X - s| = |R| / (sqrt X + s) <= (|r3| + dr)/s`, so the middle term is at
    /// most `|r3| (|r3| + dr) / (2 s^3)`. The result is `two_sum(s, c)` (exact). The
    /// propagated error: `|sqrt x - sqrt X| = |x - X| / (sqrt x + sqrt X) <= err / smin`
    /// with `smin = s - (|r3| + dr)/s <= sqrt X` (rounded down; poisoned unless positive).
    pub(crate) fn sqrt(self) -> Dd {
        if !self.valid() {
            return POISON;
        }
        if self.hi == 0.0 && self.err == 0.0 {
            return self; // exactly 0 (lo = 0 when hi = 0)
        }
        if self.hi <= 0.0 {
            return POISON;
        }
        let s = self.hi.sqrt();
        let (p, pe) = two_prod(s, s);
        let r1 = self.hi - p;
        let r2 = r1 - pe;
        let r3 = r2 + self.lo;
        let dr = (U * (r1.abs() + r2.abs() + r3.abs()) + ETA) * UP;
        let c = r3 / (2.0 * s);
        let (hi, lo) = two_sum(s, c);
        let smin = (s - ((r3.abs() + dr) / s) * UP) * DOWN;
        if smin.is_nan() || smin <= 0.0 {
            return POISON;
        }
        let own = dr / s + r3.abs() * (r3.abs() + dr) / (2.0 * s) / s / s + U * c.abs() + ETA;
        Dd::make(hi, lo, (own + self.err / smin) * UP)
    }
}

impl Add for Dd {
    type Output = Dd;
    /// `two_sum` of the high and of the low parts, then two renormalisations: the exact sum
    /// `xh + yh + xl + yl = s + e + t + f` is computed as `hi + lo` up to the roundings of
    /// `g = RN(e + t)` and `h = RN(f + e3)`, so the own error is at most `u(|g| + |h|)` (plus
    /// `ETA`); the propagated one is `x.err + y.err`.
    #[inline]
    fn add(self, o: Dd) -> Dd {
        if !(self.valid() && o.valid()) {
            return POISON;
        }
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let g = e + t;
        let (s2, e3) = two_sum(s, g);
        let h = f + e3;
        let (hi, lo) = two_sum(s2, h);
        let err = (self.err + o.err + U * g.abs() + U * h.abs() + ETA) * UP;
        Dd::make(hi, lo, err)
    }
}

impl Sub for Dd {
    type Output = Dd;
    #[inline]
    fn sub(self, o: Dd) -> Dd {
        self + (-o)
    }
}

impl Neg for Dd {
    type Output = Dd;
    #[inline]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
            err: self.err,
        }
    }
}

impl Mul for Dd {
    type Output = Dd;
    /// `XY = p + e + xh yl + xl yh + xl yl` with `two_prod(xh, yh) = (p, e)` exact; the
    /// result `two_sum(p, RN(e + RN(RN(xh yl) + RN(xl yh))))` misses `xl yl` and four
    /// roundings, each at most `u` times the magnitude of its result (plus `ETA` for the
    /// products). Propagated: `|x'y' - XY| <= |X| ye + |Y| xe + xe ye`.
    #[inline]
    fn mul(self, o: Dd) -> Dd {
        if !(self.valid() && o.valid()) {
            return POISON;
        }
        let (p, e) = two_prod(self.hi, o.hi);
        let c1 = self.hi * o.lo;
        let c2 = self.lo * o.hi;
        let s1 = c1 + c2;
        let s2 = e + s1;
        let (hi, lo) = two_sum(p, s2);
        let own =
            self.lo.abs() * o.lo.abs() + U * (c1.abs() + c2.abs() + s1.abs() + s2.abs()) + ETA;
        let prop = self.mag() * o.err + o.mag() * self.err + self.err * o.err;
        Dd::make(hi, lo, (own + prop) * UP)
    }
}

impl Field for Dd {
    /// `q1 = RN(xh / yh)`, the residual `R = X - q1 Y` computed as
    /// `r4 = ((xh - p) - pe + xl) - RN(q1 yl)` (`two_prod(q1, yh) = (p, pe)`, exact) with
    /// `|R - r4| <= dr` (five roundings), and `q2 = RN(r4 / yh)`:
    /// `X/Y = q1 + R/Y` and `|R/Y - q2| <= dr/|Y| + |r4| |yl| / (|Y| |yh|) + u|q2| + ETA`.
    /// Propagated: `|x'/y' - X/Y| <= (xe + |X/Y| ye) / |y'|`, and
    /// `|y'| >= ymin = |yh| - |yl| - ye` (rounded down; poisoned unless positive).
    fn div(self, o: Dd) -> Dd {
        if !(self.valid() && o.valid()) || o.hi == 0.0 {
            return POISON;
        }
        let ymin = (o.hi.abs() - (o.lo.abs() + o.err) * UP) * DOWN;
        if ymin.is_nan() || ymin <= 0.0 {
            return POISON;
        }
        let q1 = self.hi / o.hi;
        let (p, pe) = two_prod(q1, o.hi);
        let r1 = self.hi - p;
        let r2 = r1 - pe;
        let r3 = r2 + self.lo;
        let c = q1 * o.lo;
        let r4 = r3 - c;
        let dr = U * (r1.abs() + r2.abs() + r3.abs() + c.abs() + r4.abs()) + ETA;
        let q2 = r4 / o.hi;
        let (hi, lo) = two_sum(q1, q2);
        let own = (dr / ymin + r4.abs() * o.lo.abs() / ymin / o.hi.abs() + U * q2.abs() + ETA) * UP;
        let aq = (q1.abs() + q2.abs() + own) * UP;
        let prop = (self.err + aq * o.err) / ymin;
        Dd::make(hi, lo, (own + prop) * UP)
    }
}

impl Scalar for Dd {
    #[inline]
    fn from_f64(x: f64) -> Self {
        Dd::make(x, 0.0, 0.0)
    }
    #[inline]
    fn from_i64(x: i64) -> Self {
        if x.unsigned_abs() > 1u64 << 53 {
            return POISON;
        }
        Dd::make(x as f64, 0.0, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::{rational_from_f64, Rational};
    use crate::random::SplitMix64;
    use num_traits::Signed;

    fn exact(x: &Dd) -> Rational {
        rational_from_f64(x.hi) + rational_from_f64(x.lo)
    }

    /// Is the exact `want` within `x.err` of `x.hi + x.lo`?
    fn encloses(x: &Dd, want: &Rational) -> bool {
        (exact(x) - want).abs() <= rational_from_f64(x.err)
    }

    /// A random double-double with an exact value inside its own bound: `hi` of random
    /// sign and exponent in `[-e, e]`, `lo` up to half an ulp, `err` 0 or up to `2^-100 |hi|`,
    /// and the exact value shifted from `hi + lo` by a random fraction of `err`.
    fn random_dd(r: &mut SplitMix64, e: i32) -> (Dd, Rational) {
        let m = 1.0 + (r.next_u64() >> 12) as f64 / (1u64 << 52) as f64;
        let sign = if r.coin() { 1.0 } else { -1.0 };
        let hi = sign * m * 2f64.powi(r.below(2 * e as u64 + 1) as i32 - e);
        let lo = hi * U * ((r.next_u64() >> 11) as f64 / (1u64 << 53) as f64 - 0.5);
        let (hi, lo) = two_sum(hi, lo);
        let err = if r.coin() {
            0.0
        } else {
            hi.abs() * 2f64.powi(-100 - r.below(20) as i32)
        };
        let x = Dd { hi, lo, err };
        let frac = Rational::new((r.below(2001) as i64 - 1000).into(), 1000.into());
        let v = exact(&x) + rational_from_f64(err) * frac;
        (x, v)
    }

    /// Every operation on random inputs (exponents up to +-150, so results stay inside the
    /// model) encloses the exact result of the exact inputs, and the bound is tight (below
    /// `2^-95` relative to the operands' magnitudes).
    #[test]
    fn operations_enclose_the_exact_results() {
        let mut r = SplitMix64::new(11);
        for case in 0..20_000 {
            let (x, xv) = random_dd(&mut r, 150);
            let (mut y, mut yv) = random_dd(&mut r, 150);
            if case % 7 == 0 {
                // cancellation: y close to -x (one ulp off, or exactly -x)
                y = Dd {
                    hi: -x.hi,
                    lo: if case % 2 == 0 { -x.lo } else { -x.lo * 0.5 },
                    err: 0.0,
                };
                yv = exact(&y);
            }
            let s = x + y;
            assert!(encloses(&s, &(xv.clone() + yv.clone())), "{x:?} + {y:?}");
            let d = x - y;
            assert!(encloses(&d, &(xv.clone() - yv.clone())), "{x:?} - {y:?}");
            let p = x * y;
            assert!(encloses(&p, &(xv.clone() * yv.clone())), "{x:?} * {y:?}");
            let q = x.div(y);
            if q.valid() {
                assert!(encloses(&q, &(xv.clone() / yv.clone())), "{x:?} / {y:?}");
                let rel = q.err / q.hi.abs();
                assert!(rel < 2f64.powi(-95), "{rel:e} {x:?} {y:?} {q:?}");
            }
            let scale = x.hi.abs().max(y.hi.abs());
            assert!(s.valid() && s.err <= scale * 2f64.powi(-95) + 1e-290);
            assert!(p.valid() && p.err <= (x.hi * y.hi).abs() * 2f64.powi(-95));
            // square root of |x|: (v - err)^2 <= |xv| <= (v + err)^2
            let a = if x.hi < 0.0 { -x } else { x };
            let av = xv.abs();
            let t = a.sqrt();
            assert!(t.valid());
            let lo = exact(&t) - rational_from_f64(t.err);
            let hi = exact(&t) + rational_from_f64(t.err);
            assert!(lo.clone() * lo <= av && av <= hi.clone() * hi, "sqrt {a:?}");
            assert!(t.err <= t.hi * 2f64.powi(-95));
        }
    }

    /// Exact cases stay exact, squares have exact roots up to the bound, and inputs outside
    /// the model poison the result instead of giving a wrong bound.
    #[test]
    fn exact_cases_and_poisoning() {
        assert_eq!(ETA, 2f64.powi(-990));
        assert_eq!((MIN_HI, MAX_HI), (2f64.powi(-400), 2f64.powi(400)));
        assert_eq!((UP - 1.0, 1.0 - DOWN), (2f64.powi(-48), 2f64.powi(-48)));
        let two = Dd::from_i64(2);
        let three = Dd::from_f64(3.0);
        let six = two * three;
        assert!(six.hi == 6.0 && six.lo == 0.0 && six.err < 1e-290);
        let n = Dd::from_f64(9.0).sqrt();
        assert!(encloses(&n, &Rational::from_i64(3)));
        let z = Dd::from_f64(0.0).sqrt();
        assert_eq!((z.hi, z.err), (0.0, 0.0));
        assert!(!Dd::from_f64(1e-200).valid());
        assert!(!Dd::from_f64(f64::NAN).valid());
        assert!(!(Dd::from_f64(1e100) * Dd::from_f64(1e100)).valid());
        assert!(!Dd::from_f64(1.0).div(Dd::from_f64(0.0)).valid());
        assert!(!Dd::from_f64(-1.0).sqrt().valid());
        assert!(!(POISON + two).valid());
        // a third: enclosed, to about 2^-104
        let t = Dd::from_i64(1).div(three);
        assert!(encloses(&t, &Rational::new(1.into(), 3.into())));
        assert!(t.err < 2f64.powi(-100));
    }
}
