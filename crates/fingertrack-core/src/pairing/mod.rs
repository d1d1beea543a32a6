//! Pairing graphs (SPEC 5; Defs 3.3, 3.4, 3.6, Prop 3.2, Lemma 3.3, Lemma 3.6).
//!
//! Two rules decide which pairs of edges are paired:
//! - **literal** (paper Def 3.3, by orthogonal projection): the projection of `e_j` on
//!   `line_i` meets `e_i` and vice versa; parallel edges only when they face each other;
//!   adjacent edges always (through their shared vertex);
//! - **strict** (the default): non-parallel, `theta < pi/2`, each edge on its closed ray of the
//!   wedge and `max(a_i, a_j) <= min(b_i, b_j) cos theta`: exactly the literal pairs whose
//!   Prop 3.2 interval is non-empty (with `theta < pi/2`).
//!
//! The per-pair predicates are those of [`crate::wedge`], evaluated exactly (here through the
//! certified fast filters of the private `filter` module, which fall back to `wedge`'s exact
//! functions whenever they cannot decide). Two methods list the pairs:
//! - [`Method::BinarySearch`] (convex polygons, O(n log n + k)): each edge's band meets its
//!   two neighbours and one contiguous circular range of edges, found by two binary searches;
//!   literal pairs are the neighbours and the mutual pairs, listed by an offline sweep over an
//!   ordered set (output-sensitive: a long edge can have Θ(n) partners, and on the "pizza
//!   slice" scanning every band's range would cost Θ(n^2) while the pairs stay O(n)); strict
//!   pairs are the literal pairs that pass the strict test.
//! - [`Method::AllPairs`] (any simple polygon): every pair, pruned by a hierarchy of bounding
//!   boxes over the boundary chain; O(n^2) tests in the worst case. It gives the same graph as
//!   `BinarySearch` on convex input.
//!
//! For a non-convex polygon the literal rule is projection only: Def 3.3's shadows would also
//! ask for visibility along the normals, which point fingers do not need (SPEC 5).
//!
//! # Examples
//! ```
//! use fingertrack_core::{Polygon, pairing::{pairing_graph, PairingOptions, Rule}};
//! // TV4 scaled to integers: the strict graph is the triangle {0, 2, 4}
//! let h = Polygon::new(&[[12.0, 0.0], [102.0, 0.0], [108.0, 15.0], [48.0, 90.0],
//!                        [36.0, 90.0], [4.0, 10.0]]).unwrap();
//! let g = pairing_graph(&h, &PairingOptions::default()).unwrap();
//! let ij: Vec<(usize, usize)> = g.iter().map(|p| (p.i, p.j)).collect();
//! assert_eq!(ij, [(0, 2), (0, 4), (2, 4)]);
//! let (lo, hi) = g[1].rho_interval.unwrap();
//! assert!((lo - 32.310988842807035).abs() < 1e-9 && (hi - 96.93296652842106).abs() < 1e-9);
//! // the literal graph adds the 6 adjacent pairs and the 3 facing parallel pairs
//! let lit = pairing_graph(&h, &PairingOptions { rule: Rule::Literal, ..Default::default() }).unwrap();
//! assert_eq!(lit.len(), 12);
//! assert_eq!(lit.iter().filter(|p| p.strict).count(), 3);
//! ```

mod convex;
mod filter;
mod general;
mod small;

use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::polygon::Polygon;
use crate::wedge::{wedge_geometry, weight_intervals, WedgeGeometry};

/// Which pairs are paired (SPEC 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Rule {
    /// The strict rule: non-parallel, `theta < pi/2`, both edges on their closed rays of the
    /// wedge, `max(a_i, a_j) <= min(b_i, b_j) cos theta` (a non-empty Prop 3.2 interval).
    #[default]
    Strict,
    /// Def 3.3 by orthogonal projection (includes adjacent and facing parallel edges).
    Literal,
}

impl Rule {
    /// The name of the rule in the Python API: `"strict"` or `"literal"`.
    pub fn name(&self) -> &'static str {
        match self {
            Rule::Strict => "strict",
            Rule::Literal => "literal",
        }
    }
}

/// How the pairs are listed; every method gives the same graph (SPEC 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// `BinarySearch` for a convex polygon, `AllPairs` otherwise.
    #[default]
    Auto,
    /// The convex O(n log n + k) method (band ranges by binary search, mutual pairs by a
    /// sweep); [`Error::NotConvex`] for a non-convex polygon.
    BinarySearch,
    /// All pairs pruned by a bounding-box hierarchy: any simple polygon, O(n^2) worst case.
    AllPairs,
}

impl Method {
    /// The name of the method in the Python API: `"auto"`, `"binary_search"`, `"all_pairs"`.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::BinarySearch => "binary_search",
            Method::AllPairs => "all_pairs",
        }
    }
}

/// Options of [`pairing_graph`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairingOptions {
    /// The pairing rule (default [`Rule::Strict`]).
    pub rule: Rule,
    /// The listing method (default [`Method::Auto`]).
    pub method: Method,
    /// Def 3.6's restricted graph: drop pairs of parallel (or collinear) edges. Only the
    /// literal rule has such pairs.
    pub restricted: bool,
    /// Strict pairs with a wedge angle `theta < min_theta` (radians) are not strict: the
    /// strict rule drops them and the literal rule keeps them with `strict = false` and no
    /// intervals. Default 0, which keeps the exact answer; a user filter for nearly parallel
    /// facing edges, whose apex is far away. The comparison is on the f64 `theta`.
    pub min_theta: f64,
}

impl Default for PairingOptions {
    fn default() -> Self {
        PairingOptions {
            rule: Rule::Strict,
            method: Method::Auto,
            restricted: false,
            min_theta: 0.0,
        }
    }
}

/// One pair of the pairing graph, with the metric quantities of SPEC 5 (f64).
#[derive(Debug, Clone, PartialEq)]
pub struct Pair {
    /// The smaller edge index.
    pub i: usize,
    /// The larger edge index (`i < j`).
    pub j: usize,
    /// The edges share a vertex.
    pub adjacent: bool,
    /// The edges are parallel (exactly).
    pub parallel: bool,
    /// The pair is a strict pair (and `theta >= min_theta`).
    pub strict: bool,
    /// Apex `V = line_i ∩ line_j` (None for parallel edges; the shared vertex, exactly, for
    /// adjacent edges).
    pub apex: Option<Point>,
    /// Wedge angle `theta_ij` in `(0, pi)` (None for parallel edges).
    pub theta: Option<f64>,
    /// `(a_i, b_i)`: apex distances of the near and far ends of `e_i` along its ray `u_i`
    /// (signed: negative behind the apex, as can happen in a non-convex polygon).
    pub range_i: Option<(f64, f64)>,
    /// `(a_j, b_j)`.
    pub range_j: Option<(f64, f64)>,
    /// Prop 3.2 (corrected), strict pairs only: grip-centre apex distances
    /// `[max(a_i, a_j) / cos theta, min(b_i, b_j)]`. Where the lower end is 0 (adjacent edges
    /// at an acute vertex) `rho = 0` itself is excluded: a step needs `rho > 0`.
    pub rho_interval: Option<(f64, f64)>,
    /// Strict pairs only: the equal mutual perpendicular lengths
    /// `[max(a) tan theta, min(b) sin theta]`.
    pub length_interval: Option<(f64, f64)>,
}

impl Pair {
    /// The pair `(i, j)` of `p` with all its fields; `strict` is the exact strict rule (no
    /// `min_theta`). Works for any two distinct edges, paired or not.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when `i == j` or an index is out of range.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, pairing::Pair};
    /// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let a = Pair::of(&t, 2, 0).unwrap(); // edges CA and AB at the acute vertex A
    /// assert_eq!((a.i, a.j, a.adjacent, a.strict), (0, 2, true, true));
    /// assert_eq!(a.apex.unwrap(), t.vertices()[0]);
    /// assert_eq!(a.rho_interval.unwrap().0, 0.0);
    /// ```
    pub fn of(p: &Polygon, i: usize, j: usize) -> Result<Pair> {
        let n = p.n();
        if i == j || i >= n || j >= n {
            return Err(Error::InvalidInput(format!(
                "a pair needs two distinct edge indices below {n}, got ({i}, {j})"
            )));
        }
        let (i, j) = (i.min(j), i.max(j));
        let strict = filter::strict_pairable(p, i, j);
        Ok(make_pair(p, i, j, strict))
    }
}

/// Builds the pair record (metrics from [`wedge_geometry`] and [`weight_intervals`]).
fn make_pair(p: &Polygon, i: usize, j: usize, strict: bool) -> Pair {
    let n = p.n();
    let shared = if j == i + 1 {
        Some(j)
    } else if i == 0 && j == n - 1 {
        Some(0)
    } else {
        None
    };
    let geometry = wedge_geometry(p, i, j).map(|mut g| {
        if let Some(k) = shared {
            // adjacent edges: the apex is the shared vertex, exactly
            g.apex = p.vertices()[k];
            g.range_i = (0.0, p.edge_length(i));
            g.range_j = (0.0, p.edge_length(j));
        }
        g
    });
    let intervals = match (&geometry, strict) {
        (Some(g), true) => Some(weight_intervals(g)),
        _ => None,
    };
    Pair {
        i,
        j,
        adjacent: shared.is_some(),
        parallel: geometry.is_none(),
        strict,
        apex: geometry.map(|g: WedgeGeometry| g.apex),
        theta: geometry.map(|g| g.theta),
        range_i: geometry.map(|g| g.range_i),
        range_j: geometry.map(|g| g.range_j),
        rho_interval: intervals.map(|x| x.0),
        length_interval: intervals.map(|x| x.1),
    }
}

fn resolve(p: &Polygon, method: Method) -> Result<Method> {
    match method {
        Method::Auto if p.is_convex() => Ok(Method::BinarySearch),
        Method::Auto => Ok(Method::AllPairs),
        Method::BinarySearch if !p.is_convex() => Err(Error::NotConvex {
            method: Method::BinarySearch.name().to_string(),
        }),
        m => Ok(m),
    }
}

/// The literal pairs `i < j` by the resolved method, each passed through `keep` (which
/// returns the record to list, or None), in increasing `(i, j)` order.
fn literal_pairs_with<T: Send>(
    p: &Polygon,
    method: Method,
    keep: impl Fn(usize, usize) -> Option<T> + Sync,
) -> Result<Vec<T>> {
    Ok(match resolve(p, method)? {
        Method::BinarySearch => {
            let r = convex::band_ranges(p)?;
            convex::literal_pairs(&r, false, &keep, &keep)
        }
        _ => general::literal_pairs(p, keep),
    })
}

/// The pairing graph of `p` (SPEC 5): its pairs sorted by `(i, j)`, `i < j`, with their
/// metric quantities.
///
/// Every method gives the same pairs; which pairs exist is decided exactly (what exact
/// arithmetic on the input floats gives); the metric fields are f64.
///
/// # Errors
/// [`Error::NotConvex`] for `Method::BinarySearch` on a non-convex polygon;
/// [`Error::InvalidInput`] when `min_theta` is NaN, infinite or negative.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, pairing::*};
/// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// // an acute triangle: all three pairs are adjacent strict pairs
/// let g = pairing_graph(&t, &PairingOptions::default()).unwrap();
/// assert_eq!(g.len(), 3);
/// assert!(g.iter().all(|p| p.adjacent && p.strict));
/// let some = PairingOptions { min_theta: 1.0, ..Default::default() };
/// assert_eq!(pairing_graph(&t, &some).unwrap().len(), 2); // angle B = 0.896 is dropped
/// ```
pub fn pairing_graph(p: &Polygon, opts: &PairingOptions) -> Result<Vec<Pair>> {
    if !(opts.min_theta.is_finite() && opts.min_theta >= 0.0) {
        return Err(Error::InvalidInput(format!(
            "min_theta must be a finite angle >= 0, got {}",
            opts.min_theta
        )));
    }
    let keep_theta = |pair: &Pair| pair.theta.is_some_and(|t| t >= opts.min_theta);
    match opts.rule {
        Rule::Strict => literal_pairs_with(p, opts.method, |i, j| {
            if !filter::strict_pairable(p, i, j) {
                return None;
            }
            Some(make_pair(p, i, j, true)).filter(keep_theta)
        }),
        Rule::Literal => literal_pairs_with(p, opts.method, |i, j| {
            let strict = filter::strict_pairable(p, i, j);
            let mut pair = make_pair(p, i, j, strict);
            if opts.restricted && pair.parallel {
                return None;
            }
            if pair.strict && !keep_theta(&pair) {
                pair.strict = false;
                pair.rho_interval = None;
                pair.length_interval = None;
            }
            Some(pair)
        }),
    }
}

/// The strict pairs of `p` as `(i, j)`, `i < j`, sorted: the fast path for analysis (no
/// metrics, no `min_theta`). Convex polygons use the binary-search method, others all pairs.
///
/// # Errors
/// None in practice; the `Result` is kept for the convex method's size limit (2^31 edges).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, pairing::strict_pairs};
/// let s = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
/// assert!(strict_pairs(&s).unwrap().is_empty()); // right angles and parallel edges only
/// ```
pub fn strict_pairs(p: &Polygon) -> Result<Vec<(usize, usize)>> {
    // small convex polygons: all pairs behind a certified dot-product prefilter (batch)
    if p.is_convex() && p.is_well_scaled() && p.n() <= small::SMALL_N {
        return Ok(small::strict_pairs_small(p));
    }
    if !p.is_convex() {
        return literal_pairs_with(p, Method::AllPairs, |i, j| {
            filter::strict_pairable(p, i, j).then_some((i, j))
        });
    }
    let v = p.vertices();
    let n = v.len();
    let r = convex::band_ranges(p)?;
    // neighbours: strict exactly at an acute vertex (`convex::BandRanges::acute`): the apex
    // is the shared vertex (a = 0) and both edges lie on their rays
    let adjacent = |i: usize, j: usize| {
        let k = if j == i + 1 { i } else { n - 1 };
        (r.acute[k] != 0).then_some((i, j))
    };
    let others = |i: usize, j: usize| strict_pairable_outlined(p, i, j).then_some((i, j));
    Ok(convex::literal_pairs(&r, true, adjacent, others))
}

/// [`filter::strict_pairable`] out of line (keeps the listing loops small).
#[inline(never)]
fn strict_pairable_outlined(p: &Polygon, i: usize, j: usize) -> bool {
    filter::strict_pairable(p, i, j)
}

/// The literal pairs (Def 3.3) of a convex polygon by the O(n log n + k) method, sorted.
///
/// # Errors
/// [`Error::NotConvex`] when `p` is not convex.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, pairing::literal_pairs_convex};
/// // SPEC 5's example: e0 and e2 touch the band of each other only at endpoints
/// let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 3.0]]).unwrap();
/// assert!(literal_pairs_convex(&p).unwrap().contains(&(0, 2)));
/// ```
pub fn literal_pairs_convex(p: &Polygon) -> Result<Vec<(usize, usize)>> {
    literal_pairs_with(p, Method::BinarySearch, |i, j| Some((i, j)))
}

/// The literal pairs (Def 3.3 by projection) of any simple polygon, sorted: all pairs, pruned
/// by a bounding-box hierarchy.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, pairing::literal_pairs_all};
/// // an L-shape (non-convex)
/// let l = Polygon::new(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]]).unwrap();
/// let pairs = literal_pairs_all(&l);
/// assert!(pairs.contains(&(0, 2)) && pairs.contains(&(0, 4)));
/// ```
pub fn literal_pairs_all(p: &Polygon) -> Vec<(usize, usize)> {
    general::literal_pairs(p, |i, j| Some((i, j)))
}
