//! Exact rationals without normalisation: numerator and denominator kept as computed, one
//! reduction at the end ([`Unreduced::reduced`]). For evaluating a fixed formula (the
//! cycle coefficients) this replaces the gcd of every [`Rational`] operation by one gcd, and
//! gives the same canonical [`Rational`] (a rational number has one reduced form).

use super::{rational_from_f64, Rational, Scalar};
use crate::numeric::radical::Field;
use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};
use std::ops::{Add, Mul, Neg, Sub};

/// `n / d` with `d > 0`, not reduced.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Unreduced {
    n: BigInt,
    d: BigInt,
}

impl Unreduced {
    /// The value as a reduced [`Rational`].
    pub(crate) fn reduced(self) -> Rational {
        Rational::new(self.n, self.d)
    }

    fn zero() -> Self {
        Unreduced {
            n: BigInt::zero(),
            d: BigInt::one(),
        }
    }
}

impl Add for Unreduced {
    type Output = Unreduced;
    fn add(self, o: Unreduced) -> Unreduced {
        if self.d == o.d {
            return Unreduced {
                n: self.n + o.n,
                d: self.d,
            };
        }
        Unreduced {
            n: &self.n * &o.d + &o.n * &self.d,
            d: self.d * o.d,
        }
    }
}

impl Sub for Unreduced {
    type Output = Unreduced;
    fn sub(self, o: Unreduced) -> Unreduced {
        self + (-o)
    }
}

impl Neg for Unreduced {
    type Output = Unreduced;
    fn neg(self) -> Unreduced {
        Unreduced {
            n: -self.n,
            d: self.d,
        }
    }
}

impl Mul for Unreduced {
    type Output = Unreduced;
    fn mul(self, o: Unreduced) -> Unreduced {
        Unreduced {
            n: self.n * o.n,
            d: self.d * o.d,
        }
    }
}

impl Scalar for Unreduced {
    fn from_f64(x: f64) -> Self {
        let r = rational_from_f64(x);
        let (n, d) = r.into_raw();
        Unreduced { n, d }
    }
    fn from_i64(x: i64) -> Self {
        Unreduced {
            n: BigInt::from(x),
            d: BigInt::one(),
        }
    }
}

impl Field for Unreduced {
    /// As [`Rational`]'s: a zero divisor gives 0.
    fn div(self, o: Self) -> Self {
        if o.n.is_zero() {
            return Unreduced::zero();
        }
        let (n, d) = (self.n * o.d, self.d * o.n);
        if d.is_negative() {
            Unreduced { n: -n, d: -d }
        } else {
            Unreduced { n, d }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    /// Random formulas of the four operations on floats give the same reduced rational as
    /// [`Rational`] arithmetic.
    #[test]
    fn equals_rational_arithmetic() {
        let mut r = SplitMix64::new(9);
        for _ in 0..2000 {
            let xs: Vec<f64> = (0..6)
                .map(|_| {
                    let m = r.below(2001) as f64 - 1000.0;
                    m * 2f64.powi(r.below(40) as i32 - 20)
                })
                .collect();
            let q: Vec<Rational> = xs.iter().map(|&x| Rational::from_f64(x)).collect();
            let u: Vec<Unreduced> = xs.iter().map(|&x| Unreduced::from_f64(x)).collect();
            let want = (q[0].clone() * q[1].clone() - q[2].clone())
                .div(q[3].clone() + q[4].clone() * q[5].clone())
                + Rational::from_i64(3);
            let got = (u[0].clone() * u[1].clone() - u[2].clone())
                .div(u[3].clone() + u[4].clone() * u[5].clone())
                + Unreduced::from_i64(3);
            assert_eq!(got.reduced(), want);
        }
    }
}
