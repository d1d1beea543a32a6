//! Shared set-up of the fingertrack benchmarks (SPEC 12): the polygon families, the sizes,
//! the read-pass baseline and the sampling plan per size.
//!
//! Every bench target in `benches/benches/` measures its algorithm on the same three
//! families ([`Family::Random`]: the seeded generator; [`Family::Arc`] and [`Family::Pizza`]:
//! the adversarial families of SPEC 4-5) at n = 10^3, 10^4, ... up to
//! [`max_n`] (`FINGERTRACK_BENCH_MAX_N`, default 10^6; set it to 10000000 by hand for the
//! linear-ish paths at 10^7), and beside it, in the same run, the baseline [`read_pass`]: one
//! pass reading every coordinate, so that a figure can be read as a ratio to it.
//!
//! ```text
//! cargo bench -p fingertrack-benches                       # all, up to 10^6
//! FINGERTRACK_BENCH_MAX_N=10000000 cargo bench -p fingertrack-benches --bench analyze
//! cargo bench -p fingertrack-benches --bench shadow -- --quick
//! ```
//!
//! The bench targets have `harness = false` and (Cargo's default for benches) `test = false`,
//! so `cargo test --workspace` never builds or runs them; CI compiles them with
//! `cargo bench -p fingertrack-benches --no-run`.
//!
//! # Examples
//! ```
//! use fingertrack_benches::{read_pass, sizes_up_to, Family};
//! let p = Family::Pizza.polygon(1000);
//! assert_eq!(p.n(), 1000);
//! assert!(p.is_convex());
//! assert!(read_pass(&p) > 0.0);
//! assert_eq!(sizes_up_to(100_000, 10_000), vec![1_000, 10_000]);
//! ```
#![warn(missing_docs)]

use fingertrack_core::random::{arc_over_long_edge, pizza_slice, random_convex_polygon};
use fingertrack_core::Polygon;
use std::time::Duration;

/// Name of the environment variable with the largest benchmarked n.
pub const MAX_N_VAR: &str = "FINGERTRACK_BENCH_MAX_N";

/// Default largest n (10^6): a full `cargo bench` stays within minutes.
pub const DEFAULT_MAX_N: usize = 1_000_000;

/// Seed of the random family (the same as `benches/benches/pairing.rs`).
pub const RANDOM_SEED: u64 = 12;

/// Largest n of `FINGERTRACK_BENCH_MAX_N` (default [`DEFAULT_MAX_N`]; unparsable values
/// fall back to the default).
///
/// # Examples
/// ```
/// assert!(fingertrack_benches::max_n() >= 1);
/// ```
pub fn max_n() -> usize {
    std::env::var(MAX_N_VAR)
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(DEFAULT_MAX_N)
}

/// The powers of ten from 10^3 up to `min(top, cap)`.
///
/// # Examples
/// ```
/// use fingertrack_benches::sizes_up_to;
/// assert_eq!(sizes_up_to(10_000_000, 1_000_000).len(), 4);
/// assert_eq!(sizes_up_to(999, 10_000), Vec::<usize>::new());
/// ```
pub fn sizes_up_to(top: usize, cap: usize) -> Vec<usize> {
    let top = top.min(cap);
    let mut out = vec![];
    let mut n = 1_000usize;
    while n <= top {
        out.push(n);
        n = match n.checked_mul(10) {
            Some(m) => m,
            None => break,
        };
    }
    out
}

/// The benchmarked sizes: powers of ten from 10^3 to `min(max_n(), cap)` (pass
/// `usize::MAX` for the linear-ish paths, 10^6 for those that keep per-edge vectors).
///
/// # Examples
/// ```
/// assert_eq!(fingertrack_benches::sizes(1_000), vec![1_000]);
/// ```
pub fn sizes(cap: usize) -> Vec<usize> {
    sizes_up_to(max_n(), cap)
}

/// A polygon family of the benchmarks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// `random_convex_polygon(n, RANDOM_SEED)` (Valtr on an integer lattice).
    Random,
    /// `arc_over_long_edge(n)`: an arc of short edges over one long edge (SPEC 4).
    Arc,
    /// `pizza_slice(n)`: a circular arc of long edges and a rounded tip of tiny edges at its
    /// centre of curvature (SPEC 5).
    Pizza,
}

impl Family {
    /// The three families, in report order.
    pub const ALL: [Family; 3] = [Family::Random, Family::Arc, Family::Pizza];

    /// Short name used in benchmark ids: `random`, `arc`, `pizza`.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(fingertrack_benches::Family::Arc.name(), "arc");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Family::Random => "random",
            Family::Arc => "arc",
            Family::Pizza => "pizza",
        }
    }

    /// The coordinates of the family's `n`-gon (counter-clockwise, exact integers).
    ///
    /// # Panics
    /// If the generator rejects `n` (below 3, or 4 for the pizza slice, or above 2^24): a
    /// benchmark set-up error.
    pub fn coords(self, n: usize) -> Vec<[f64; 2]> {
        match self {
            Family::Random => random_convex_polygon(n, RANDOM_SEED),
            Family::Arc => arc_over_long_edge(n),
            Family::Pizza => pizza_slice(n),
        }
        .unwrap_or_else(|e| panic!("{} {n}-gon: {e}", self.name()))
    }

    /// The family's `n`-gon as a validated [`Polygon`].
    ///
    /// # Panics
    /// As [`Family::coords`], or if validation fails (the generators are exactly convex).
    pub fn polygon(self, n: usize) -> Polygon {
        Polygon::new(&self.coords(n)).unwrap_or_else(|e| panic!("{} {n}-gon: {e}", self.name()))
    }
}

/// The baseline: one pass reading every coordinate of `p` (the sum of all x and y).
///
/// # Examples
/// ```
/// use fingertrack_core::Polygon;
/// let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 2.0]]).unwrap();
/// assert_eq!(fingertrack_benches::read_pass(&p), 3.0);
/// ```
#[inline(never)]
pub fn read_pass(p: &Polygon) -> f64 {
    p.vertices().iter().map(|q| q.x + q.y).sum()
}

/// The same baseline over raw coordinates (before validation).
///
/// # Examples
/// ```
/// assert_eq!(fingertrack_benches::read_pass_coords(&[[1.0, 2.0], [3.0, 4.0]]), 10.0);
/// ```
#[inline(never)]
pub fn read_pass_coords(c: &[[f64; 2]]) -> f64 {
    c.iter().map(|q| q[0] + q[1]).sum()
}

/// Seeded random convex octagons, `count` of them, flat (the batch-throughput workload).
///
/// # Examples
/// ```
/// let rings = fingertrack_benches::random_octagons(3);
/// assert_eq!(rings.len(), 3);
/// assert!(rings.iter().all(|r| r.len() == 8));
/// ```
pub fn random_octagons(count: usize) -> Vec<Vec<[f64; 2]>> {
    (0..count as u64)
        .map(|s| random_convex_polygon(8, s).unwrap_or_else(|e| panic!("octagon {s}: {e}")))
        .collect()
}

/// Sample size and measurement time for a benchmark at size `n`: fewer, longer samples for
/// the large sizes so that a full run stays within minutes.
///
/// # Examples
/// ```
/// let (samples, time) = fingertrack_benches::sampling(1_000_000);
/// assert_eq!(samples, 10);
/// assert!(time.as_secs() >= 1);
/// ```
pub fn sampling(n: usize) -> (usize, Duration) {
    if n >= 1_000_000 {
        (10, Duration::from_secs(4))
    } else if n >= 100_000 {
        (10, Duration::from_secs(3))
    } else {
        (30, Duration::from_secs(2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_are_convex_with_exactly_n_vertices() {
        for f in Family::ALL {
            for n in [4usize, 8, 1000] {
                let p = f.polygon(n);
                assert_eq!(p.n(), n, "{}", f.name());
                assert!(p.is_convex(), "{}", f.name());
            }
        }
    }

    #[test]
    fn read_pass_is_the_coordinate_sum() {
        let c = Family::Random.coords(1000);
        let p = Polygon::new(&c).expect("valid");
        // counter-clockwise input keeps its vertex order, so the sums agree exactly
        let naive: f64 = c.iter().map(|q| q[0] + q[1]).sum();
        assert_eq!(read_pass(&p), naive);
        assert_eq!(read_pass_coords(&c), naive);
    }

    #[test]
    fn sizes_are_powers_of_ten() {
        assert_eq!(
            sizes_up_to(10_000_000, usize::MAX),
            vec![1_000, 10_000, 100_000, 1_000_000, 10_000_000]
        );
        assert_eq!(sizes_up_to(50_000, usize::MAX), vec![1_000, 10_000]);
        assert_eq!(
            sizes_up_to(usize::MAX, usize::MAX).last(),
            Some(&10usize.pow(19))
        );
    }
}
