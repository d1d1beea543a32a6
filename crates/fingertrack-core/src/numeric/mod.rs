//! Exact and filtered arithmetic behind every combinatorial decision (SPEC 8).
//!
//! A decision is the sign of a polynomial in the input coordinates. It is written once,
//! generically over [`Scalar`], and evaluated first in [`Interval`] arithmetic (f64 with
//! outward rounding: a certified enclosure of the exact value) and, only when the
//! enclosure contains zero, again in exact rationals ([`Rational`], arbitrary precision).
//! The answer is therefore always what exact arithmetic on the input floats gives.
//! Sums of square roots (cycle feasibility) have their own exact sign in [`radical`].
//!
//! # Examples
//! ```
//! use fingertrack_core::numeric::{filtered_sign, Scalar};
//! // sign of a*b - c with a = 0.1, b = 10, c = 1 (in binary, 0.1*10 is not exactly 1)
//! fn expr<T: Scalar>(x: &[T]) -> T { x[0].clone() * x[1].clone() - x[2].clone() }
//! let s = filtered_sign(&[0.1, 10.0, 1.0], expr::<fingertrack_core::numeric::Interval>,
//!                       expr::<fingertrack_core::numeric::Rational>);
//! assert_eq!(s, 1); // 0.1 is stored as 0.1000000000000000055511151231257827
//! ```

pub(crate) mod ddouble;
mod interval;
pub mod radical;
pub(crate) mod unreduced;

pub use interval::Interval;

use num_bigint::BigInt;
use num_traits::{Signed, Zero};
use std::ops::{Add, Mul, Neg, Sub};

/// Exact rational numbers (every finite f64 converts exactly).
pub type Rational = num_rational::BigRational;

/// The ring operations a decision polynomial is written with.
pub trait Scalar:
    Clone + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// The exact value of a finite float (an enclosure of it for intervals).
    fn from_f64(x: f64) -> Self;
    /// The exact value of a small integer.
    fn from_i64(x: i64) -> Self;
}

impl Scalar for Rational {
    fn from_f64(x: f64) -> Self {
        rational_from_f64(x)
    }
    fn from_i64(x: i64) -> Self {
        Rational::from_integer(BigInt::from(x))
    }
}

/// Exact conversion of a finite float to a rational (non-finite input gives 0; callers
/// validate coordinates before any decision).
///
/// # Examples
/// ```
/// use fingertrack_core::numeric::{rational_from_f64, Rational};
/// assert_eq!(rational_from_f64(0.5), Rational::new(1.into(), 2.into()));
/// ```
pub fn rational_from_f64(x: f64) -> Rational {
    Rational::from_float(x).unwrap_or_else(Rational::zero)
}

/// Sign (-1, 0, +1) of an exact rational.
pub fn rational_sign(x: &Rational) -> i8 {
    if x.is_zero() {
        0
    } else if x.is_positive() {
        1
    } else {
        -1
    }
}

/// The exact sign of a polynomial of the inputs, evaluated as an interval first and exactly
/// only when the interval does not decide.
///
/// `f_interval` and `f_exact` must be the same generic function instantiated at
/// [`Interval`] and [`Rational`].
pub fn filtered_sign(
    inputs: &[f64],
    f_interval: impl Fn(&[Interval]) -> Interval,
    f_exact: impl Fn(&[Rational]) -> Rational,
) -> i8 {
    const CAP: usize = 32;
    let decided = if inputs.len() <= CAP {
        let mut buf = [Interval::point(0.0); CAP];
        for (b, &x) in buf.iter_mut().zip(inputs) {
            *b = Interval::point(x);
        }
        f_interval(&buf[..inputs.len()]).sign()
    } else {
        let iv: Vec<Interval> = inputs.iter().map(|&x| Interval::point(x)).collect();
        f_interval(&iv).sign()
    };
    if let Some(s) = decided {
        return s;
    }
    let ex: Vec<Rational> = inputs.iter().map(|&x| rational_from_f64(x)).collect();
    rational_sign(&f_exact(&ex))
}

/// Evaluates the sign of a generic polynomial function `$f` of the float slice `$x`,
/// filtered ([`Interval`]) then exact ([`Rational`]).
#[macro_export]
macro_rules! exact_sign {
    ($f:ident, $x:expr) => {
        $crate::numeric::filtered_sign(
            $x,
            $f::<$crate::numeric::Interval>,
            $f::<$crate::numeric::Rational>,
        )
    };
}
