//! Exact signs of sums of square roots (cycle feasibility, SPEC 5 "Exactness").
//!
//! Every metric quantity of a robust cycle (apex distances, the interval ends
//! `max(a)/cos theta` and `min(b)`, the transfer `l` between two apexes on one edge line, the
//! tracker bounds) is a rational multiple of the square root of one squared edge length
//! `|d_e|^2`, which is rational because the coordinates are dyadic floats. Deciding a
//! feasibility condition is therefore the sign of a [`RadicalSum`]
//! `S = sum_k q_k sqrt(r_k)` with rational `q_k` and non-negative rational `r_k`.
//!
//! The sign is decided in two stages:
//! 1. **filter**: an [`Interval`] enclosure of `S` (f64 with outward rounding); when it
//!    excludes zero its sign is the answer;
//! 2. **exact**: the radicands are normalised (made integer, square factors pulled out, equal
//!    radicands and radicands whose ratio is a rational square grouped, so
//!    `sqrt(2) + sqrt(8) - sqrt(18)` becomes `0 * sqrt(2)`), and the sign is found by
//!    recursive elimination: writing `S = A + B sqrt(r)` with `A`, `B` free of `sqrt(r)`,
//!    `sign S = sign A` if `B = 0` or `sign A = sign B`, `sign B` if `A = 0`, and otherwise
//!    `sign A * sign(A^2 - B^2 r)`. Products of radicals are kept as subsets (bit masks) of the
//!    base radicands, so the method is valid without any independence assumption.
//!
//! The exact stage is exponential in the number of distinct radicands. It therefore runs under
//! a documented **work budget** ([`DEFAULT_WORK_BUDGET`], counted in 64-bit word products
//! of the big-integer multiplications); when the budget is exceeded the answer is `None`
//! ("unknown"), never a guess, and the caller must not claim anything from it.
//!
//! # Examples
//! ```
//! use fingertrack_core::numeric::{radical::RadicalSum, Rational};
//! let q = |n: i64| Rational::from_integer(n.into());
//! let mut s = RadicalSum::new();
//! s.push(q(1), q(2)).unwrap();
//! s.push(q(1), q(8)).unwrap();
//! s.push(q(-1), q(18)).unwrap(); // sqrt 2 + 2 sqrt 2 - 3 sqrt 2
//! assert_eq!(s.sign(), Some(0));
//! s.push(Rational::new(1.into(), 1_000_000_000_000i64.into()), q(3)).unwrap();
//! assert_eq!(s.sign(), Some(1));
//! ```

use super::{rational_sign, Interval, Rational, Scalar};
use crate::error::{Error, Result};
use num_bigint::{BigInt, Sign};
use num_traits::{One, Signed, ToPrimitive, Zero};

/// Default work budget of the exact stage, in 64-bit word products of big-integer
/// multiplications (about a second of work on the development machine in the worst case).
/// Sums with up to 6 distinct radicands of moderate size always finish far below it.
pub const DEFAULT_WORK_BUDGET: u64 = 200_000_000;

/// Largest number of distinct base radicands the exact stage accepts (the dense
/// multilinear representation has `2^k` coefficients); more gives "unknown".
pub const MAX_EXACT_RADICANDS: usize = 20;

/// Field operations on top of [`Scalar`]: the division the cycle quantities need.
///
/// Implemented for [`Rational`] (exact; a zero divisor gives 0 instead of a panic, callers
/// rule zero divisors out with exact predicates first) and for [`Interval`] (outward rounded;
/// a divisor interval containing 0 gives an undecided NaN interval).
pub trait Field: Scalar {
    /// `self / o`.
    fn div(self, o: Self) -> Self;
}

impl Field for Rational {
    fn div(self, o: Self) -> Self {
        if o.is_zero() {
            Rational::zero()
        } else {
            self / o
        }
    }
}

impl Field for Interval {
    fn div(self, o: Self) -> Self {
        interval_div(self, o)
    }
}

/// Outward-rounded quotient of two intervals (undecided NaN when `b` contains zero).
///
/// # Examples
/// ```
/// use fingertrack_core::numeric::{Interval, radical::interval_div};
/// let q = interval_div(Interval::point(1.0), Interval::point(3.0));
/// assert!(q.lo < 1.0 / 3.0 && q.hi > 1.0 / 3.0);
/// assert_eq!(interval_div(Interval::point(1.0), Interval::point(4.0)), Interval::point(0.25));
/// assert_eq!(interval_div(Interval::point(1.0), Interval::point(0.0)).sign(), None);
/// ```
pub fn interval_div(a: Interval, b: Interval) -> Interval {
    let nan = Interval {
        lo: f64::NAN,
        hi: f64::NAN,
    };
    if !(b.lo > 0.0 || b.hi < 0.0) || a.lo.is_nan() || a.hi.is_nan() {
        return nan;
    }
    if a.is_point() && b.is_point() {
        let q = a.lo / b.lo;
        // exact quotient test: the residual a - q b is exact with an fma (normal range)
        if q.is_finite() && (q == 0.0 && a.lo == 0.0 || q.abs() >= 1e-290) {
            let r = (-q).mul_add(b.lo, a.lo);
            if r == 0.0 {
                return Interval::point(q);
            }
        }
    }
    let c = [a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi];
    if c.iter().any(|x| x.is_nan()) {
        return nan;
    }
    let lo = c.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = c.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    Interval {
        lo: lo.next_down(),
        hi: hi.next_up(),
    }
}

/// A certified enclosure of an exact rational (its nearest float widened by two ulps;
/// infinite ends when it is out of the f64 range).
///
/// # Examples
/// ```
/// use fingertrack_core::numeric::{Rational, radical::rational_enclosure};
/// let third = Rational::new(1.into(), 3.into());
/// let e = rational_enclosure(&third);
/// assert!(e.lo < 1.0 / 3.0 && 1.0 / 3.0 < e.hi);
/// ```
pub fn rational_enclosure(q: &Rational) -> Interval {
    if q.is_zero() {
        return Interval::point(0.0);
    }
    match q.to_f64() {
        Some(v) if v.is_finite() => {
            if q.denom().is_one() && v.abs() < 9.0e15 {
                return Interval::point(v); // small integers convert exactly
            }
            Interval {
                lo: v.next_down().next_down(),
                hi: v.next_up().next_up(),
            }
        }
        _ => Interval {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        },
    }
}

/// An exact real number `sum_k q_k sqrt(r_k)` with rational coefficients `q_k` and
/// non-negative rational radicands `r_k` (a rational term is `q sqrt(1)`).
///
/// # Examples
/// ```
/// use fingertrack_core::numeric::{radical::RadicalSum, Rational};
/// let q = |n: i64| Rational::from_integer(n.into());
/// // sqrt(2) + sqrt(3) against sqrt(10)
/// let s = RadicalSum::from_terms(&[(q(1), q(2)), (q(1), q(3)), (q(-1), q(10))]).unwrap();
/// assert_eq!(s.sign(), Some(-1)); // 3.146... < 3.162...
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RadicalSum {
    terms: Vec<(Rational, Rational)>,
}

/// The outcome of an exact sign computation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SignOutcome {
    /// The sign (-1, 0, +1), or `None` when the work budget was exceeded (unknown).
    pub sign: Option<i8>,
    /// Work spent in the exact stage (word products; 0 when the filter decided).
    pub work: u64,
    /// Did the exact stage run (the filter could not decide)?
    pub exact_path: bool,
}

impl RadicalSum {
    /// The empty sum (zero).
    pub fn new() -> Self {
        RadicalSum { terms: Vec::new() }
    }

    /// A sum from `(q, r)` pairs.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] if a radicand is negative.
    pub fn from_terms(terms: &[(Rational, Rational)]) -> Result<Self> {
        let mut s = RadicalSum::new();
        for (q, r) in terms {
            s.push(q.clone(), r.clone())?;
        }
        Ok(s)
    }

    /// Adds the term `q sqrt(r)`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] if `r < 0`.
    pub fn push(&mut self, q: Rational, r: Rational) -> Result<()> {
        if r.is_negative() {
            return Err(Error::InvalidInput(format!(
                "radicand must be non-negative, got {r}"
            )));
        }
        self.terms.push((q, r));
        Ok(())
    }

    /// Adds a rational term `q` (= `q sqrt(1)`).
    pub fn push_rational(&mut self, q: Rational) {
        self.terms.push((q, Rational::one()));
    }

    /// The `(q, r)` terms as pushed.
    pub fn terms(&self) -> &[(Rational, Rational)] {
        &self.terms
    }

    /// Number of terms as pushed.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// No terms at all (the value 0)?
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// A certified f64 enclosure of the value.
    pub fn enclosure(&self) -> Interval {
        let mut acc = Interval::point(0.0);
        for (q, r) in &self.terms {
            acc = acc + rational_enclosure(q) * rational_enclosure(r).sqrt();
        }
        acc
    }

    /// An f64 approximation of the value (midpoint of the enclosure).
    pub fn approx(&self) -> f64 {
        self.enclosure().mid()
    }

    /// The exact sign with the [`DEFAULT_WORK_BUDGET`] (`None`: budget exceeded).
    pub fn sign(&self) -> Option<i8> {
        self.sign_with_budget(DEFAULT_WORK_BUDGET).sign
    }

    /// The exact sign within `budget` word products (filter first).
    pub fn sign_with_budget(&self, budget: u64) -> SignOutcome {
        if let Some(s) = self.enclosure().sign() {
            return SignOutcome {
                sign: Some(s),
                work: 0,
                exact_path: false,
            };
        }
        self.exact_sign(budget)
    }

    /// The exact sign without the filter (for tests of the elimination itself).
    pub fn exact_sign(&self, budget: u64) -> SignOutcome {
        let norm = normalize(&self.terms);
        let mut work = Work { used: 0, budget };
        let sign = if norm.bases.len() > MAX_EXACT_RADICANDS {
            None
        } else {
            let k = norm.bases.len();
            let table = SqrtTable::new(&norm.bases);
            sign_rec(&norm.poly, &norm.bases, k, &table, &mut work)
        };
        SignOutcome {
            sign,
            work: work.used,
            exact_path: true,
        }
    }
}

struct Work {
    used: u64,
    budget: u64,
}

impl Work {
    /// Charges one multiplication; false when over budget.
    fn charge(&mut self, a: &BigInt, b: &BigInt) -> bool {
        let wa = a.bits().div_ceil(64).max(1);
        let wb = b.bits().div_ceil(64).max(1);
        self.used = self.used.saturating_add(wa.saturating_mul(wb));
        self.used <= self.budget
    }
}

/// Normalised form: integer coefficients of a dense multilinear polynomial in the square
/// roots of the integer `bases` (index = bit mask of the bases in the monomial).
struct Normalized {
    bases: Vec<BigInt>,
    poly: Vec<BigInt>,
}

const SMALL_ODD_PRIMES: [u32; 24] = [
    3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97,
];

/// Exact integer square root if `n` is a perfect square.
fn exact_isqrt(n: &BigInt) -> Option<BigInt> {
    if n.is_negative() {
        return None;
    }
    let s = n.sqrt();
    if &(&s * &s) == n {
        Some(s)
    } else {
        None
    }
}

fn normalize(terms: &[(Rational, Rational)]) -> Normalized {
    let mut rational = Rational::zero();
    let mut bases: Vec<BigInt> = Vec::new();
    let mut coefs: Vec<Rational> = Vec::new();
    for (q, r) in terms {
        if q.is_zero() || r.is_zero() {
            continue;
        }
        // sqrt(n/d) = sqrt(n d) / d
        let (n, d) = (r.numer().clone(), r.denom().clone());
        let mut big = &n * &d;
        let mut coef = q / Rational::from_integer(d);
        if let Some(s) = exact_isqrt(&big) {
            rational += coef * Rational::from_integer(s);
            continue;
        }
        if let Some(tz) = big.trailing_zeros() {
            let half = tz / 2;
            if half > 0 {
                big >>= 2 * half as usize;
                coef *= Rational::from_integer(BigInt::one() << half as usize);
            }
        }
        for &p in &SMALL_ODD_PRIMES {
            let p2 = BigInt::from(p * p);
            while (&big % &p2).is_zero() {
                big /= &p2;
                coef *= Rational::from_integer(BigInt::from(p));
            }
        }
        if big.is_one() {
            rational += coef;
            continue;
        }
        let mut placed = false;
        for (m, b) in bases.iter().enumerate() {
            if *b == big {
                coefs[m] += coef.clone();
                placed = true;
                break;
            }
            // sqrt(big) = sqrt(big/g) / sqrt(b/g) * sqrt(b) when both quotients are squares
            let g = gcd(&big, b);
            if g.is_one() {
                continue;
            }
            if let (Some(sa), Some(sb)) = (exact_isqrt(&(&big / &g)), exact_isqrt(&(b / &g))) {
                coefs[m] += coef.clone() * Rational::new(sa, sb);
                placed = true;
                break;
            }
        }
        if !placed {
            bases.push(big);
            coefs.push(coef);
        }
    }
    // drop vanished terms
    let mut kept_b = Vec::new();
    let mut kept_c = Vec::new();
    for (b, c) in bases.into_iter().zip(coefs) {
        if !c.is_zero() {
            kept_b.push(b);
            kept_c.push(c);
        }
    }
    // common positive denominator
    let mut l = rational.denom().clone();
    for c in &kept_c {
        l = lcm(&l, c.denom());
    }
    let to_int = |c: &Rational| (c.numer() * (&l / c.denom())).clone();
    let k = kept_b.len();
    let mut poly = Vec::new();
    if k <= MAX_EXACT_RADICANDS {
        poly = vec![BigInt::zero(); 1usize << k];
        poly[0] = to_int(&rational);
        for (m, c) in kept_c.iter().enumerate() {
            poly[1 << m] = to_int(c);
        }
    }
    Normalized {
        bases: kept_b,
        poly,
    }
}

fn gcd(a: &BigInt, b: &BigInt) -> BigInt {
    let (mut x, mut y) = (a.abs(), b.abs());
    while !y.is_zero() {
        let r = &x % &y;
        x = y;
        y = r;
    }
    x
}

fn lcm(a: &BigInt, b: &BigInt) -> BigInt {
    if a.is_zero() || b.is_zero() {
        return BigInt::one();
    }
    let g = gcd(a, b);
    (a / g) * b
}

/// Interval enclosures of `prod_{i in mask} sqrt(base_i)` for every mask.
struct SqrtTable {
    iv: Vec<Interval>,
}

impl SqrtTable {
    fn new(bases: &[BigInt]) -> Self {
        let k = bases.len().min(MAX_EXACT_RADICANDS);
        let roots: Vec<Interval> = bases
            .iter()
            .take(k)
            .map(|b| bigint_enclosure(b, 0).sqrt())
            .collect();
        let mut iv = vec![Interval::point(1.0); 1usize << k];
        for mask in 1usize..(1 << k) {
            let low = mask.trailing_zeros() as usize;
            iv[mask] = iv[mask & (mask - 1)] * roots[low];
        }
        SqrtTable { iv }
    }
}

/// Enclosure of `c / 2^shift`.
fn bigint_enclosure(c: &BigInt, shift: u64) -> Interval {
    if c.is_zero() {
        return Interval::point(0.0);
    }
    let (lo_i, exact) = if shift == 0 {
        (c.clone(), true)
    } else {
        let s = c >> shift as usize; // floor
        let exact = (&s << shift as usize) == *c;
        (s, exact)
    };
    let widen = |v: f64| Interval {
        lo: v.next_down().next_down(),
        hi: v.next_up().next_up(),
    };
    let lo_f = lo_i.to_f64().unwrap_or(f64::NAN);
    if !lo_f.is_finite() {
        return Interval {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        };
    }
    if exact {
        if lo_i.bits() <= 53 {
            return Interval::point(lo_f);
        }
        return widen(lo_f);
    }
    let hi_f = (lo_i + BigInt::one()).to_f64().unwrap_or(f64::NAN);
    Interval {
        lo: widen(lo_f).lo,
        hi: widen(hi_f).hi,
    }
}

/// Filter at one recursion level: the enclosure of the polynomial over the first `k` bases.
fn filter_sign(poly: &[BigInt], k: usize, table: &SqrtTable) -> Option<i8> {
    let maxbits = poly.iter().map(|c| c.bits()).max().unwrap_or(0);
    let shift = maxbits.saturating_sub(900);
    let mut acc = Interval::point(0.0);
    for (mask, c) in poly.iter().enumerate().take(1usize << k) {
        if c.is_zero() {
            continue;
        }
        acc = acc + bigint_enclosure(c, shift) * table.iv[mask];
    }
    acc.sign()
}

fn poly_sign_trivial(poly: &[BigInt]) -> Option<i8> {
    let mut nonzero = poly.iter().filter(|c| !c.is_zero());
    match (nonzero.next(), nonzero.next()) {
        (None, _) => Some(0),
        (Some(c), None) => Some(match c.sign() {
            Sign::Minus => -1,
            Sign::NoSign => 0,
            Sign::Plus => 1,
        }),
        _ => None,
    }
}

/// Sign of `sum_mask poly[mask] prod_{i in mask} sqrt(bases[i])` over the first `k` bases.
fn sign_rec(
    poly: &[BigInt],
    bases: &[BigInt],
    k: usize,
    table: &SqrtTable,
    work: &mut Work,
) -> Option<i8> {
    if let Some(s) = poly_sign_trivial(poly) {
        return Some(s); // zero, or one monomial: the sign of its coefficient
    }
    if k == 0 {
        return Some(bigint_sign(&poly[0]));
    }
    if let Some(s) = filter_sign(poly, k, table) {
        return Some(s);
    }
    let half = 1usize << (k - 1);
    let (a, b) = poly.split_at(half);
    let sb = sign_rec(b, bases, k - 1, table, work)?;
    let sa = sign_rec(a, bases, k - 1, table, work)?;
    if sb == 0 {
        return Some(sa);
    }
    if sa == 0 {
        return Some(sb);
    }
    if sa == sb {
        return Some(sa);
    }
    // A^2 - r B^2 over the first k-1 bases
    let prods = mask_products(bases, k - 1, work)?;
    let mut q = square(a, &prods, work)?;
    let b2 = square(b, &prods, work)?;
    let r = &bases[k - 1];
    for (qm, bm) in q.iter_mut().zip(b2.iter()) {
        if !bm.is_zero() {
            if !work.charge(bm, r) {
                return None;
            }
            *qm -= bm * r;
        }
    }
    let s = sign_rec(&q, bases, k - 1, table, work)?;
    Some(sa * s)
}

fn bigint_sign(c: &BigInt) -> i8 {
    match c.sign() {
        Sign::Minus => -1,
        Sign::NoSign => 0,
        Sign::Plus => 1,
    }
}

/// `prod_{i in mask} bases[i]` for every mask over the first `k` bases.
fn mask_products(bases: &[BigInt], k: usize, work: &mut Work) -> Option<Vec<BigInt>> {
    let mut t = vec![BigInt::one(); 1usize << k];
    for mask in 1usize..(1 << k) {
        let low = mask.trailing_zeros() as usize;
        let rest = mask & (mask - 1);
        if !work.charge(&t[rest], &bases[low]) {
            return None;
        }
        t[mask] = &t[rest] * &bases[low];
    }
    Some(t)
}

/// The square of a multilinear polynomial in the square roots (monomials multiply by XOR
/// of masks, with the common radicands squared out into the coefficient).
fn square(x: &[BigInt], prods: &[BigInt], work: &mut Work) -> Option<Vec<BigInt>> {
    let len = x.len();
    let mut out = vec![BigInt::zero(); len];
    let nz: Vec<usize> = (0..len).filter(|&m| !x[m].is_zero()).collect();
    for (ai, &m) in nz.iter().enumerate() {
        // diagonal: x_m^2 prod(m)
        if !work.charge(&x[m], &x[m]) {
            return None;
        }
        let sq = &x[m] * &x[m];
        if !work.charge(&sq, &prods[m]) {
            return None;
        }
        out[0] += sq * &prods[m];
        for &n in &nz[ai + 1..] {
            if !work.charge(&x[m], &x[n]) {
                return None;
            }
            let mut t = &x[m] * &x[n];
            let common = m & n;
            if common != 0 {
                if !work.charge(&t, &prods[common]) {
                    return None;
                }
                t *= &prods[common];
            }
            out[m ^ n] += t << 1;
        }
    }
    Some(out)
}

/// Exact sign of a rational (re-exported convenience for callers of this module).
pub fn sign_of_rational(q: &Rational) -> i8 {
    rational_sign(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> Rational {
        Rational::from_integer(n.into())
    }

    fn qq(n: i64, d: i64) -> Rational {
        Rational::new(n.into(), d.into())
    }

    /// High-precision reference: value * 10^digits via integer square roots.
    fn reference_sign(terms: &[(Rational, Rational)], digits: u32) -> i8 {
        let scale = BigInt::from(10).pow(digits);
        let mut acc = Rational::zero();
        for (c, r) in terms {
            // sqrt(r) ~ isqrt(r * scale^2) / scale, error below 1/scale
            let num = r.numer() * &scale * &scale;
            let root = (num / r.denom()).sqrt();
            acc += c * Rational::new(root, scale.clone());
        }
        // error bound: sum |c| / scale (+ rounding), so demand a clear margin
        let bound: Rational = terms
            .iter()
            .map(|(c, _)| c.abs())
            .fold(Rational::zero(), |a, b| a + b)
            * Rational::new(BigInt::from(2), scale.clone());
        if acc > bound {
            1
        } else if acc < -bound {
            -1
        } else {
            0
        }
    }

    #[test]
    fn classic_identity_is_zero() {
        let s = RadicalSum::from_terms(&[(q(1), q(2)), (q(1), q(8)), (q(-1), q(18))]).unwrap();
        assert_eq!(s.exact_sign(DEFAULT_WORK_BUDGET).sign, Some(0));
        assert_eq!(s.sign(), Some(0));
        // and a tiny perturbation is seen
        let mut t = s.clone();
        t.push(qq(-1, 1_000_000_000_000_000), q(1)).unwrap();
        assert_eq!(t.sign(), Some(-1));
    }

    #[test]
    fn nested_identity_needs_elimination() {
        // 3 sqrt(6) - sqrt(54) = 0 (54 = 9 * 6)
        let s = RadicalSum::from_terms(&[(q(3), q(6)), (q(-1), q(54))]).unwrap();
        assert_eq!(s.exact_sign(DEFAULT_WORK_BUDGET).sign, Some(0));
        // sqrt(2) + sqrt(3) = 3.14626436994197234232...: against a 16-digit rational
        let v = RadicalSum::from_terms(&[
            (q(1), q(2)),
            (q(1), q(3)),
            (-qq(31462643699419726, 10_000_000_000_000_000), q(1)),
        ])
        .unwrap();
        let want = reference_sign(v.terms(), 40);
        assert_eq!(v.exact_sign(DEFAULT_WORK_BUDGET).sign, Some(want));
    }

    #[test]
    fn random_sums_match_high_precision() {
        let mut seed = 12345u64;
        let mut next = |m: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % m
        };
        let mut exact_runs = 0;
        for case in 0..400 {
            let k = 1 + next(5) as usize;
            let mut terms = Vec::new();
            for _ in 0..k {
                let c = next(21) as i64 - 10;
                let r = 1 + next(30) as i64;
                terms.push((q(c), q(r)));
            }
            // near-cancelling constant: minus the rounded value
            let approx: f64 = terms
                .iter()
                .map(|(c, r)| c.to_f64().unwrap() * r.to_f64().unwrap().sqrt())
                .sum();
            if case % 2 == 0 {
                let den = 1i64 << 40;
                terms.push((-qq((approx * den as f64).round() as i64, den), q(1)));
            }
            let s = RadicalSum::from_terms(&terms).unwrap();
            let out = s.exact_sign(DEFAULT_WORK_BUDGET);
            exact_runs += usize::from(out.exact_path);
            assert_eq!(out.sign, Some(reference_sign(&terms, 60)), "{terms:?}");
            assert_eq!(s.sign(), out.sign);
        }
        assert!(exact_runs > 0);
    }

    #[test]
    fn five_independent_radicands_near_zero() {
        // sqrt 2 + sqrt 3 + sqrt 5 + sqrt 7 + sqrt 11 against a 30-digit rational bracket
        let base = [2i64, 3, 5, 7, 11];
        let mut terms: Vec<(Rational, Rational)> = base.iter().map(|&b| (q(1), q(b))).collect();
        // value 10.8600 ...: compute with the reference at 40 digits, subtract truncation
        let scale = BigInt::from(10).pow(30);
        let mut acc = BigInt::zero();
        for &b in &base {
            acc += (BigInt::from(b) * &scale * &scale).sqrt();
        }
        let trunc = Rational::new(acc.clone() - BigInt::from(base.len()), scale.clone());
        terms.push((-trunc, q(1)));
        let s = RadicalSum::from_terms(&terms).unwrap();
        let out = s.exact_sign(DEFAULT_WORK_BUDGET);
        assert!(out.exact_path);
        assert_eq!(out.sign, Some(1));
        let mut terms2 = terms.clone();
        terms2.pop();
        terms2.push((-Rational::new(acc + BigInt::from(base.len()), scale), q(1)));
        let s2 = RadicalSum::from_terms(&terms2).unwrap();
        assert_eq!(s2.exact_sign(DEFAULT_WORK_BUDGET).sign, Some(-1));
    }

    #[test]
    fn budget_exceeded_is_unknown_not_a_guess() {
        let base = [2i64, 3, 5, 7, 11, 13, 17];
        let mut terms: Vec<(Rational, Rational)> = base.iter().map(|&b| (q(1), q(b))).collect();
        let scale = BigInt::from(10).pow(40);
        let mut acc = BigInt::zero();
        for &b in &base {
            acc += (BigInt::from(b) * &scale * &scale).sqrt();
        }
        terms.push((-Rational::new(acc, scale), q(1)));
        let s = RadicalSum::from_terms(&terms).unwrap();
        assert_eq!(s.enclosure().sign(), None);
        let out = s.exact_sign(10);
        assert_eq!(out.sign, None);
        assert!(out.work > 10);
        let full = s.exact_sign(DEFAULT_WORK_BUDGET);
        assert_eq!(full.sign, Some(1));
        assert_eq!(full.sign, Some(reference_sign(&terms, 80)));
    }

    #[test]
    fn rational_radicands_and_squares() {
        // sqrt(9/4) = 3/2; sqrt(1/2) = sqrt(2)/2
        let s = RadicalSum::from_terms(&[
            (q(2), qq(9, 4)),
            (q(-3), q(1)),
            (q(2), qq(1, 2)),
            (q(-1), q(2)),
        ])
        .unwrap();
        assert_eq!(s.exact_sign(DEFAULT_WORK_BUDGET).sign, Some(0));
        assert!(RadicalSum::new().push(q(1), q(-1)).is_err());
    }

    #[test]
    fn huge_and_tiny_radicands() {
        // dyadic extremes: sqrt(2^-1000) * 2^500 = 1
        let tiny = Rational::new(BigInt::one(), BigInt::one() << 1000usize);
        let big = Rational::from_integer(BigInt::one() << 500usize);
        let s = RadicalSum::from_terms(&[(big.clone(), tiny.clone()), (q(-1), q(1))]).unwrap();
        assert_eq!(s.sign(), Some(0));
        let r3 = Rational::new(BigInt::from(3), BigInt::one() << 1000usize);
        let s = RadicalSum::from_terms(&[(big, r3), (q(-3), q(1))]).unwrap();
        assert_eq!(s.sign(), Some(-1)); // sqrt(3) - 3 < 0
    }

    #[test]
    fn interval_division_encloses() {
        let a = Interval::point(1.0);
        let b = Interval::point(3.0);
        let c = interval_div(a, b);
        let exact = Rational::new(1.into(), 3.into());
        let e = |x: f64| crate::numeric::rational_from_f64(x);
        assert!(e(c.lo) < exact && exact < e(c.hi));
        let d = interval_div(
            Interval { lo: -1.0, hi: 2.0 },
            Interval { lo: 2.0, hi: 4.0 },
        );
        assert!(d.lo <= -0.5 && d.hi >= 1.0);
    }
}
