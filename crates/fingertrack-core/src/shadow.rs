//! Edge shadows and the extended shadow polygon (Defs 3.1, 3.2; SPEC 4).
//!
//! # Definitions
//! For edge `e_i = (v_i, v_{i+1})` with unit inward normal `n_i`, the **exit function**
//! `s*(x)` of a point `x` of `e_i` is where the ray `x + s n_i, s >= 0` first leaves the
//! **closed** polygon: grazing a vertex or running along an edge is not leaving. The
//! **shadow** of `e_i` is `{x + s n_i : x in e_i, 0 <= s <= s*(x)}` (Def 3.2).
//!
//! The rays from the two endpoints are the paper's `e_i^L` (at `v_i`) and `e_i^R` (at
//! `v_{i+1}`); their exits `v_i^L`, `v_i^R` are [`NormalExit`]s (Def 3.1). SPEC rule: at an
//! acute or right vertex the normal leaves at once and the exit is the vertex itself
//! (distance 0; at a right vertex the normal runs along the neighbouring edge, which the
//! rule does not count).
//!
//! For a convex polygon the shadow is `{x in P : 0 <= (x - v_i)·t_i <= |e_i|}`, bounded by
//! `e_i`, the two normal segments and the boundary chain between the exits. For a
//! non-convex polygon the outline ([`Shadow::vertices`]) is traced from the exit function
//! itself: the boundary of the closure of the shadow's interior (see [`Shadow`]).
//!
//! | function | returns |
//! |---|---|
//! | [`normal_exit`], [`normal_exits`] | exits with coordinates ([`NormalExit`], 48 bytes) |
//! | [`exit_refs`], [`exit_from_ref`] | the compact form ([`ExitRef`], 8 bytes), coordinates on demand |
//! | [`edge_shadow`], [`edge_shadows`] | shadows with outlines ([`Shadow`]) |
//! | [`extended_shadow_polygon`] | Def 3.1's extended polygon ([`ExtendedShadowPolygon`]) |
//!
//! # Exactness
//! Every combinatorial answer (which edge an exit lies on, whether it is exactly a vertex,
//! which side of a normal line a vertex is on, whether a contact is an exit or a graze, the
//! order of contacts along a normal and of exits along an edge, which exits coincide, which
//! round to the same float) is what exact arithmetic on the input floats gives. Signs of
//! dot and cross products go through a certified f64 filter ([`FILTER_REL`]) in front of
//! [`crate::predicates`]; positions along a line or an edge are compared through interval
//! enclosures or static error bounds, with the exact polynomials
//! ([`crate::numeric::filtered_sign`], rational fallback) deciding whenever those overlap.
//! Coordinates and distances are f64 (metric outputs): axis-parallel cases are exact,
//! others within a few ulps on well-conditioned input.
//!
//! # Algorithms
//! - Convex polygons: `val(v) = (v - v_i)·(v_{i+1} - v_i)` is monotone along the part of the
//!   boundary where the exit is searched, so each exit is a binary search (O(log n),
//!   [`ExitMethod::BinarySearch`]); [`ExitMethod::Sweep`] gallops (exponential then binary
//!   search) from the previous edge's exit, O(log distance moved) per exit, which stays
//!   O(n log n) on the families where exits do not advance monotonically (an arc of tiny
//!   edges over a long edge; the pizza slice) and is O(n) on ordinary polygons. Large
//!   polygons are split into parallel chunks (rayon), each galloping from its own start.
//! - General simple polygons: the first exit event along each normal line, found with a
//!   best-first query of a parry2d-f64 [`Bvh`] over the edges (O(n log n) typical, O(n^2)
//!   worst case, [`ExitMethod::Bvh`]) or by scanning every edge ([`ExitMethod::Scan`], O(n)
//!   per ray). The BVH only proposes candidates (conservatively, see
//!   [`PRUNE_MARGIN_REL`]). Outlines: one line query and one region query per outline
//!   vertex.
//! - Extended polygon: the exits bucketed by edge (counting sort), sorted along each edge.
//!
//! # Examples
//! ```
//! use fingertrack_core::{Polygon, shadow::{edge_shadows, extended_shadow_polygon}};
//! // the integer quadrilateral of SPEC 5: the normal of e_0 at v_1 = (1, 0) exits exactly
//! // at the vertex (1, 3)
//! let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 3.0]]).unwrap();
//! let s = edge_shadows(&p);
//! assert_eq!(s[0].exit_right.at_vertex, Some(3));
//! assert_eq!(s[0].exit_right.distance, 3.0);
//! let x = extended_shadow_polygon(&p);
//! assert!(x.vertices.len() <= 3 * p.n());
//! ```

use crate::exact_sign;
use crate::geometry::{Point, Vector};
use crate::numeric::{rational_from_f64, Interval, Rational, Scalar};
use crate::polygon::Polygon;
use crate::predicates;
use crate::{Error, Result};
use num_traits::ToPrimitive;
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy, TraversalAction};
use rayon::prelude::*;

/// Relative error bound of the f64 filter in front of the exact dot/cross-product signs:
/// `(b - a)·(d - c)` evaluated in f64 is within `FILTER_REL * (|p| + |q|)` of the exact value
/// (`p`, `q` the two computed products; Shewchuk's bound for this expression is
/// `(3 + 16 eps) eps` with `eps = 2^-53`, this is `8 eps`). Below it, or on overflow or
/// underflow, the exact predicates of [`crate::predicates`] decide. Not a tolerance: it
/// never changes an answer.
pub const FILTER_REL: f64 = 4.0 * f64::EPSILON;

/// Conservative enlargement of every bounding-box test of the BVH queries, relative to the
/// polygon's coordinate scale (largest coordinate magnitude plus bounding-box diagonal). It
/// only lets more candidate edges through to the exact tests (the f64 box tests have errors
/// far below it), so it never changes a result.
pub const PRUNE_MARGIN_REL: f64 = 1e-10;

/// Below this many vertices the general method scans all edges instead of building a BVH.
const SCAN_BELOW: usize = 48;
/// Minimum number of edges per parallel job.
const PAR_MIN_LEN: usize = 1 << 13;

/// Where the inward normal ray from an endpoint of edge `i` first exits the closed polygon
/// (Def 3.1: `v_i^L` for the ray `e_i^L` at `v_i`, `v_i^R` for `e_i^R` at `v_{i+1}`).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::normal_exit};
/// let sq = Polygon::new(&[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]).unwrap();
/// // right angle: the exit is the vertex itself
/// let e = normal_exit(&sq, 0, false);
/// assert_eq!((e.at_vertex, e.distance), (Some(0), 0.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalExit {
    /// The exit point (f64; exactly the vertex when `at_vertex` is set).
    pub point: Point,
    /// The edge containing the exit, in the half-open convention: `edge = k` when the exit
    /// lies on `[v_k, v_{k+1})`; an exit exactly at vertex `v_k` reports `edge = k` (it is on
    /// `e_{k-1}` too).
    pub edge: usize,
    /// `Some(k)` when the exit is exactly vertex `v_k` (decided exactly).
    pub at_vertex: Option<usize>,
    /// `s*`: the distance from the ray's origin to the exit (f64).
    pub distance: f64,
}

/// A normal exit without its coordinates (8 bytes): the edge containing it, in the
/// half-open convention of [`NormalExit::edge`], and whether it is exactly the vertex
/// `v_edge`. The combinatorial part of a [`NormalExit`]; [`exit_refs`] computes all of them
/// without writing coordinates, [`exit_from_ref`] adds the coordinates of one.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::{exit_refs, normal_exits}};
/// let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 3.0]]).unwrap();
/// let r = exit_refs(&p);
/// assert_eq!(r[0][1].at_vertex(), Some(3));
/// let full = normal_exits(&p);
/// assert!(r.iter().zip(&full).all(|(r, f)| r[0].edge() == f.0.edge && r[1].edge() == f.1.edge));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ExitRef(u64);

const AT_VERTEX_BIT: u64 = 1 << 63;

impl ExitRef {
    #[inline]
    fn vertex(k: usize) -> ExitRef {
        ExitRef(k as u64 | AT_VERTEX_BIT)
    }
    #[inline]
    fn cross(m: usize) -> ExitRef {
        ExitRef(m as u64)
    }
    /// The edge containing the exit (`k` when the exit is on `[v_k, v_{k+1})`).
    #[inline]
    pub fn edge(self) -> usize {
        (self.0 & !AT_VERTEX_BIT) as usize
    }
    /// `Some(k)` when the exit is exactly vertex `v_k`.
    #[inline]
    pub fn at_vertex(self) -> Option<usize> {
        (self.0 & AT_VERTEX_BIT != 0).then(|| self.edge())
    }
    /// The compact form of a full exit.
    #[inline]
    pub fn of(e: &NormalExit) -> ExitRef {
        match e.at_vertex {
            Some(k) => ExitRef::vertex(k),
            None => ExitRef::cross(e.edge),
        }
    }
}

/// The shadow of one edge (Def 3.2) and the exits of its two end normals (Def 3.1).
///
/// `vertices` is the outline of the shadow region, counter-clockwise, starting `v_i`,
/// `v_{i+1}`, consecutive duplicates removed:
/// - **convex polygon**: `v_i, v_{i+1}`, the exit `v_i^R` of the normal at `v_{i+1}`, the
///   polygon vertices strictly between the exits, the exit `v_i^L` of the normal at `v_i`
///   (exits that are `v_i`/`v_{i+1}` themselves, at acute or right vertices, appear once).
/// - **non-convex polygon**: the boundary of the regularised shadow (the closure of its
///   interior), traced exactly: up the normal at `v_{i+1}`, then right to left along the
///   pieces of the edges where the normals exit, joined by normal-direction segments at the
///   vertices where `s*` jumps (reflex vertices where the boundary turns away from `e_i`,
///   and vertices that poke into the band), then down the normal at `v_i`. A single normal
///   that grazes a vertex and runs on beyond where its neighbours exit adds no area and is
///   not part of the outline, so in such degenerate positions `exit_left`/`exit_right` can
///   lie above the outline's corner. Every other vertex of the outline is a polygon vertex
///   or lies on a polygon edge (f64 intersection).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::edge_shadow};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [0.0, 3.0]]).unwrap();
/// let s = edge_shadow(&p, 0);
/// assert_eq!(s.vertices.len(), 4); // right angles at both ends: the whole quadrilateral
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Shadow {
    /// The edge `i`.
    pub edge: usize,
    /// Exit of the normal at `v_i` (the paper's `e_i^L -> v_i^L`).
    pub exit_left: NormalExit,
    /// Exit of the normal at `v_{i+1}` (`e_i^R -> v_i^R`).
    pub exit_right: NormalExit,
    /// Outline of the shadow region, counter-clockwise (see the type's docs).
    pub vertices: Vec<Point>,
}

/// The extended shadow polygon (Def 3.1): the polygon with every exit point inserted as a
/// vertex, listed from `v_0` counter-clockwise, the inserted points sorted along each edge.
///
/// Exits exactly equal to each other or to a vertex are merged (exact tests). Distinct
/// points whose coordinates round to the same f64 as a neighbour's are kept and `flagged`;
/// their stored coordinates are then correctly rounded (so flagged neighbours are equal
/// f64 points). Other inserted coordinates are f64 approximations within a few ulps.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::extended_shadow_polygon};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [5.0, 2.0], [1.0, 3.0]]).unwrap();
/// let x = extended_shadow_polygon(&p);
/// assert_eq!(x.vertices[0], p.vertices()[0]);
/// assert_eq!(x.vertices.len(), x.parent_edge.len());
/// assert!(x.vertices.len() <= 3 * p.n());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ExtendedShadowPolygon {
    /// Vertices, counter-clockwise from `v_0`.
    pub vertices: Vec<Point>,
    /// One per fragment: fragment `k` joins `vertices[k]` and `vertices[k+1 mod len]` and
    /// lies on original edge `parent_edge[k]`.
    pub parent_edge: Vec<usize>,
    /// `inserted[k]`: vertex `k` is an inserted exit point (not an original vertex).
    pub inserted: Vec<bool>,
    /// `flagged[k]`: vertex `k` is exactly distinct from a neighbour but has the same f64
    /// coordinates.
    pub flagged: Vec<bool>,
    /// `original[k]`: the original vertex index of vertex `k` (None for inserted points).
    pub original: Vec<Option<usize>>,
}

/// How the exits are computed (every method gives the same combinatorial answer and the
/// same coordinates).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::{normal_exits, normal_exits_with, ExitMethod}};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [5.0, 2.0], [1.0, 3.0]]).unwrap();
/// let a = normal_exits_with(&p, ExitMethod::BinarySearch).unwrap();
/// assert_eq!(a, normal_exits_with(&p, ExitMethod::Bvh).unwrap());
/// assert_eq!(a, normal_exits(&p));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ExitMethod {
    /// [`ExitMethod::Sweep`] for convex polygons, [`ExitMethod::Bvh`] otherwise
    /// ([`ExitMethod::Scan`] below 48 vertices).
    #[default]
    Auto,
    /// Convex only: an independent binary search per exit, O(log n).
    BinarySearch,
    /// Convex only: galloping sweep from the previous edge's exit.
    Sweep,
    /// Any simple polygon: ray queries against a BVH of the edges.
    Bvh,
    /// Any simple polygon: every edge tested for every ray, O(n) per ray.
    Scan,
}

impl ExitMethod {
    fn name(self) -> &'static str {
        match self {
            ExitMethod::Auto => "auto",
            ExitMethod::BinarySearch => "binary_search",
            ExitMethod::Sweep => "sweep",
            ExitMethod::Bvh => "bvh",
            ExitMethod::Scan => "scan",
        }
    }
}

// ---------------------------------------------------------------------------------------
// public functions

/// The exit of the inward normal of edge `i` (taken mod n) at `v_i` (`from_end = false`,
/// Def 3.1's `v_i^L`) or at `v_{i+1}` (`from_end = true`, `v_i^R`).
///
/// Convex polygons: binary search, O(log n). Others: every edge is tested, O(n) (use
/// [`normal_exits`] for all of them at once).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::normal_exit};
/// let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 3.0]]).unwrap();
/// let e = normal_exit(&p, 0, true); // normal at (1, 0) pointing up
/// assert_eq!((e.at_vertex, e.edge, e.point.y), (Some(3), 3, 3.0));
/// ```
pub fn normal_exit(p: &Polygon, i: usize, from_end: bool) -> NormalExit {
    let v = p.vertices();
    let i = i % v.len();
    if p.is_convex() {
        convex_exit(v, i, from_end)
    } else {
        let g = General::new(v, false);
        g.literal_exit(i, from_end)
    }
}

/// Both end-normal exits of every edge: element `i` is `(exit_left, exit_right)` of edge
/// `i` (the exits at `v_i` and at `v_{i+1}`). [`ExitMethod::Auto`].
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::normal_exits};
/// let p = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// let e = normal_exits(&p);
/// // the triangle is acute: every exit is the vertex itself
/// assert!(e.iter().all(|(l, r)| l.distance == 0.0 && r.distance == 0.0));
/// ```
pub fn normal_exits(p: &Polygon) -> Vec<(NormalExit, NormalExit)> {
    exits_impl(p, auto_method(p))
}

/// [`normal_exits`] with a chosen method.
///
/// # Errors
/// [`Error::NotConvex`] for [`ExitMethod::BinarySearch`] or [`ExitMethod::Sweep`] on a
/// non-convex polygon.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, Error, shadow::{normal_exits_with, ExitMethod}};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 1.0], [0.0, 4.0]]).unwrap();
/// assert!(matches!(normal_exits_with(&p, ExitMethod::Sweep), Err(Error::NotConvex { .. })));
/// assert_eq!(normal_exits_with(&p, ExitMethod::Scan).unwrap(),
///            normal_exits_with(&p, ExitMethod::Bvh).unwrap());
/// ```
pub fn normal_exits_with(p: &Polygon, method: ExitMethod) -> Result<Vec<(NormalExit, NormalExit)>> {
    let method = resolve(p, method)?;
    Ok(exits_impl(p, method))
}

/// The compact exits of every edge: element `i` is `[left, right]` of edge `i`, as in
/// [`normal_exits`] but without coordinates (8 bytes per exit instead of 48): the fast path
/// for the pairing's exit ranges. [`ExitMethod::Auto`].
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::exit_refs};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]).unwrap();
/// // right angles everywhere: every exit is the normal's own vertex
/// assert!(exit_refs(&p).iter().enumerate().all(|(i, r)|
///     r[0].at_vertex() == Some(i) && r[1].at_vertex() == Some((i + 1) % 4)));
/// ```
pub fn exit_refs(p: &Polygon) -> Vec<[ExitRef; 2]> {
    refs_impl(p, auto_method(p))
}

/// [`exit_refs`] with a chosen method.
///
/// # Errors
/// [`Error::NotConvex`] for a convex-only method on a non-convex polygon.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::{exit_refs, exit_refs_with, ExitMethod}};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [5.0, 2.0], [1.0, 3.0]]).unwrap();
/// assert_eq!(exit_refs_with(&p, ExitMethod::BinarySearch).unwrap(), exit_refs(&p));
/// ```
pub fn exit_refs_with(p: &Polygon, method: ExitMethod) -> Result<Vec<[ExitRef; 2]>> {
    let method = resolve(p, method)?;
    Ok(refs_impl(p, method))
}

/// The full exit (with coordinates and distance) of the normal of edge `i` at `v_i`
/// (`from_end = false`) or `v_{i+1}` whose compact form is `r` (from [`exit_refs`]); equal
/// to the corresponding element of [`normal_exits`].
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::{exit_refs, exit_from_ref, normal_exits}};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [5.0, 2.0], [1.0, 3.0]]).unwrap();
/// let r = exit_refs(&p);
/// assert_eq!(exit_from_ref(&p, 2, true, r[2][1]), normal_exits(&p)[2].1);
/// ```
pub fn exit_from_ref(p: &Polygon, i: usize, from_end: bool, r: ExitRef) -> NormalExit {
    let v = p.vertices();
    let n = v.len();
    let i = i % n;
    let (p0, p1) = (&v[i], &v[idx(i + 1, n)]);
    let dir = Dir::of(p0, p1);
    let r = ExitRef((r.edge() % n) as u64 | (r.0 & AT_VERTEX_BIT));
    full_exit(v, r, if from_end { p1 } else { p0 }, &dir)
}

/// The shadow of edge `i` (taken mod n), Def 3.2, with its two end-normal exits.
///
/// Convex polygons: O(log n + k) for an outline of k vertices. Others: O(n) per outline
/// vertex (no index is built; use [`edge_shadows`] for all edges).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::edge_shadow};
/// // TV4 hexagon, integer version: edge 3 is the short top cut
/// let p = Polygon::new(&[[12.0, 0.0], [102.0, 0.0], [108.0, 15.0], [48.0, 90.0],
///                        [36.0, 90.0], [4.0, 10.0]]).unwrap();
/// let s = edge_shadow(&p, 3);
/// // its normals point straight down and exit on the bottom edge
/// assert_eq!((s.exit_left.point.x, s.exit_left.point.y, s.exit_left.edge), (48.0, 0.0, 0));
/// assert_eq!((s.exit_right.point.x, s.exit_right.distance), (36.0, 90.0));
/// ```
pub fn edge_shadow(p: &Polygon, i: usize) -> Shadow {
    let v = p.vertices();
    let i = i % v.len();
    if p.is_convex() {
        let l = convex_exit(v, i, false);
        let r = convex_exit(v, i, true);
        convex_shadow(v, i, l, r)
    } else {
        let g = General::new(v, false);
        let l = g.literal_exit(i, false);
        let r = g.literal_exit(i, true);
        let vertices = g.trace_outline(i);
        Shadow {
            edge: i,
            exit_left: l,
            exit_right: r,
            vertices,
        }
    }
}

/// The shadows of all edges (Def 3.2), element `i` for edge `i`. [`ExitMethod::Auto`].
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::edge_shadows};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 1.0], [0.0, 4.0]]).unwrap();
/// let s = edge_shadows(&p);
/// // the bottom edge of this notched square: the normals at both ends run up the sides
/// // (right angles, exits at the vertices); the outline follows the notch
/// assert_eq!(s[0].vertices.len(), 5);
/// ```
pub fn edge_shadows(p: &Polygon) -> Vec<Shadow> {
    shadows_impl(p, auto_method(p))
}

/// [`edge_shadows`] with a chosen method. The convex methods trace the outline along the
/// boundary chain; [`ExitMethod::Bvh`] and [`ExitMethod::Scan`] use the general tracer
/// (which gives the same outline on convex input).
///
/// # Errors
/// [`Error::NotConvex`] for a convex-only method on a non-convex polygon.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::{edge_shadows_with, ExitMethod}};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [5.0, 2.0], [1.0, 3.0]]).unwrap();
/// assert_eq!(edge_shadows_with(&p, ExitMethod::Sweep).unwrap(),
///            edge_shadows_with(&p, ExitMethod::Scan).unwrap());
/// ```
pub fn edge_shadows_with(p: &Polygon, method: ExitMethod) -> Result<Vec<Shadow>> {
    let method = resolve(p, method)?;
    Ok(shadows_impl(p, method))
}

/// The extended shadow polygon (Def 3.1): the polygon with all exit points inserted.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::extended_shadow_polygon};
/// // the exit of e_0's normal at v_1 is exactly the vertex (1, 3): merged, not inserted
/// let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 3.0]]).unwrap();
/// let x = extended_shadow_polygon(&p);
/// assert_eq!(x.inserted.iter().filter(|&&b| b).count(), 2);
/// assert!(x.flagged.iter().all(|&f| !f));
/// ```
pub fn extended_shadow_polygon(p: &Polygon) -> ExtendedShadowPolygon {
    build_extended(p.vertices(), &exit_refs(p))
}

/// Does the inward normal of edge `i` at `v_i` (`from_end = false`) or `v_{i+1}` enter
/// the polygon, i.e. is the interior angle there greater than 90 degrees? Exact. When it
/// does not, the exit is the vertex itself (SPEC 4).
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, shadow::normal_enters};
/// let p = Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [5.0, 2.0], [1.0, 3.0]]).unwrap();
/// assert!(normal_enters(&p, 0, true)); // angle at (4, 0) is obtuse
/// assert!(!normal_enters(&p, 0, false)); // angle at (0, 0) is acute
/// ```
pub fn normal_enters(p: &Polygon, i: usize, from_end: bool) -> bool {
    let v = p.vertices();
    enters(v, i % v.len(), from_end)
}

// ---------------------------------------------------------------------------------------
// fast filtered signs (certified f64 filter, exact fallback through crate::predicates)

/// Exact sign of `(b - a)·(d - c)`.
#[inline(always)]
fn dsign(a: &Point, b: &Point, c: &Point, d: &Point) -> i8 {
    let p = (b.x - a.x) * (d.x - c.x);
    let q = (b.y - a.y) * (d.y - c.y);
    let s = p + q;
    let bound = (p.abs() + q.abs()) * FILTER_REL + 1e-300;
    if s > bound {
        1
    } else if s < -bound {
        -1
    } else {
        predicates::dot_sign(a, b, c, d)
    }
}

/// Exact sign of `(b - o)·d` for the fixed `o` and `d = q - o'` of a search (`d` computed
/// once, exactly as [`dsign`] would): the same filter as [`dsign`].
#[inline(always)]
fn dsign_hoisted(o: &Point, b: &Point, d: (f64, f64), c: &Point, q: &Point) -> i8 {
    let p = (b.x - o.x) * d.0;
    let r = (b.y - o.y) * d.1;
    let s = p + r;
    let bound = (p.abs() + r.abs()) * FILTER_REL + 1e-300;
    if s > bound {
        1
    } else if s < -bound {
        -1
    } else {
        predicates::dot_sign(o, b, c, q)
    }
}

/// Exact sign of `det(b - a, d - c)`.
#[inline(always)]
fn csign(a: &Point, b: &Point, c: &Point, d: &Point) -> i8 {
    let p = (b.x - a.x) * (d.y - c.y);
    let q = (b.y - a.y) * (d.x - c.x);
    let s = p - q;
    let bound = (p.abs() + q.abs()) * FILTER_REL + 1e-300;
    if s > bound {
        1
    } else if s < -bound {
        -1
    } else {
        predicates::cross_sign(a, b, c, d)
    }
}

// ---------------------------------------------------------------------------------------
// decision polynomials (generic: interval filter, exact rational fallback)

#[inline(always)]
fn dot_rel<T: Scalar>(x: &[T], a: usize, o: usize, d0: usize, d1: usize) -> T {
    // (P_a - P_o) . (P_d1 - P_d0) for points stored as pairs at the given slots
    (x[2 * a].clone() - x[2 * o].clone()) * (x[2 * d1].clone() - x[2 * d0].clone())
        + (x[2 * a + 1].clone() - x[2 * o + 1].clone())
            * (x[2 * d1 + 1].clone() - x[2 * d0 + 1].clone())
}

#[inline(always)]
fn det_rel<T: Scalar>(x: &[T], d0: usize, d1: usize, a: usize, o: usize) -> T {
    // det(P_d1 - P_d0, P_a - P_o)
    (x[2 * d1].clone() - x[2 * d0].clone()) * (x[2 * a + 1].clone() - x[2 * o + 1].clone())
        - (x[2 * d1 + 1].clone() - x[2 * d0 + 1].clone()) * (x[2 * a].clone() - x[2 * o].clone())
}

/// Points: 0 = o (on the line), 1 = p0, 2 = p1 (d = p1 - p0), 3 = a, 4 = b, 5 = r.
/// With alpha = (a-o).d, beta = (b-o).d and x the crossing of segment ab with the line
/// through o perpendicular to d: sign det(d, x - r) = sign(value) * sign(alpha - beta).
fn cross_pos<T: Scalar>(x: &[T]) -> T {
    let alpha = dot_rel(x, 3, 0, 1, 2);
    let beta = dot_rel(x, 4, 0, 1, 2);
    alpha * det_rel(x, 1, 2, 4, 5) - beta * det_rel(x, 1, 2, 3, 5)
}

/// Points: 0 = o, 1 = p0, 2 = p1, 3 = a1, 4 = b1, 5 = a2, 6 = b2. The crossings x1, x2 of
/// the two segments with the line through o perpendicular to d:
/// sign det(d, x1 - x2) = sign(value) * sign(alpha1 - beta1) * sign(alpha2 - beta2).
fn cross_cross<T: Scalar>(x: &[T]) -> T {
    let a1 = dot_rel(x, 3, 0, 1, 2);
    let b1 = dot_rel(x, 4, 0, 1, 2);
    let a2 = dot_rel(x, 5, 0, 1, 2);
    let b2 = dot_rel(x, 6, 0, 1, 2);
    let n1 = a1.clone() * det_rel(x, 1, 2, 4, 0) - b1.clone() * det_rel(x, 1, 2, 3, 0);
    let n2 = a2.clone() * det_rel(x, 1, 2, 6, 0) - b2.clone() * det_rel(x, 1, 2, 5, 0);
    n1 * (a2 - b2) - n2 * (a1 - b1)
}

/// Points: 0 = a, 1 = b (the edge), 2 = o1, 3 = p1, 4 = q1 (first line: through o1,
/// perpendicular to q1 - p1), 5 = o2, 6 = p2, 7 = q2. With t_k = alpha_k / (alpha_k -
/// beta_k) the parameters of the crossings on ab:
/// sign(t1 - t2) = sign(value) * sign(alpha1) * sign(alpha2) when both cross properly.
fn on_edge_order<T: Scalar>(x: &[T]) -> T {
    let a1 = dot_rel(x, 0, 2, 3, 4);
    let b1 = dot_rel(x, 1, 2, 3, 4);
    let a2 = dot_rel(x, 0, 5, 6, 7);
    let b2 = dot_rel(x, 1, 5, 6, 7);
    a2 * b1 - a1 * b2
}

/// `n / d` as an enclosure (None when `d` may be zero or anything is not finite).
#[inline]
fn iv_div(n: Interval, d: Interval) -> Option<Interval> {
    let (n, d) = if d.lo > 0.0 {
        (n, d)
    } else if d.hi < 0.0 {
        (-n, -d)
    } else {
        return None;
    };
    if !(n.lo.is_finite() && n.hi.is_finite() && d.hi.is_finite()) {
        return None;
    }
    let c = [n.lo / d.lo, n.lo / d.hi, n.hi / d.lo, n.hi / d.hi];
    let lo = c[0].min(c[1]).min(c[2]).min(c[3]);
    let hi = c[0].max(c[1]).max(c[2]).max(c[3]);
    Some(Interval {
        lo: lo.next_down(),
        hi: hi.next_up(),
    })
}

#[inline]
fn ivp(p: &Point) -> [Interval; 2] {
    [Interval::point(p.x), Interval::point(p.y)]
}

/// Enclosure of `det(d, x - p0)` (`d = p1 - p0`) for the crossing `x` of segment `ab` with
/// the line through `o` perpendicular to `d`; None when undecided (then the exact
/// polynomials decide).
#[inline]
fn cross_position(o: &Point, p0: &Point, p1: &Point, a: &Point, b: &Point) -> Option<Interval> {
    let [ox, oy] = ivp(o);
    let [p0x, p0y] = ivp(p0);
    let [p1x, p1y] = ivp(p1);
    let [ax, ay] = ivp(a);
    let [bx, by] = ivp(b);
    let (dx, dy) = (p1x - p0x, p1y - p0y);
    let alpha = (ax - ox) * dx + (ay - oy) * dy;
    let beta = (bx - ox) * dx + (by - oy) * dy;
    let sa = dx * (ay - p0y) - dy * (ax - p0x);
    let sb = dx * (by - p0y) - dy * (bx - p0x);
    iv_div(alpha * sb - beta * sa, alpha - beta)
}

/// Enclosure of `det(d, z - p0)`.
#[inline]
fn vertex_position(p0: &Point, p1: &Point, z: &Point) -> Interval {
    let [p0x, p0y] = ivp(p0);
    let [p1x, p1y] = ivp(p1);
    let [zx, zy] = ivp(z);
    (p1x - p0x) * (zy - p0y) - (p1y - p0y) * (zx - p0x)
}

#[inline]
fn pack<const N: usize>(pts: [&Point; N]) -> Vec<f64> {
    let mut v = Vec::with_capacity(2 * N);
    for p in pts {
        v.push(p.x);
        v.push(p.y);
    }
    v
}

// ---------------------------------------------------------------------------------------
// geometry helpers

#[inline(always)]
fn idx(k: usize, n: usize) -> usize {
    if k >= n {
        k - n
    } else {
        k
    }
}

/// Is the interior angle at the ray's origin greater than 90 degrees?
fn enters(v: &[Point], i: usize, from_end: bool) -> bool {
    let n = v.len();
    let (prev, w, next) = if from_end {
        (&v[i], &v[idx(i + 1, n)], &v[idx(i + 2, n)])
    } else {
        (&v[(i + n - 1) % n], &v[i], &v[idx(i + 1, n)])
    };
    predicates::orient(prev, w, next) < 0 || dsign(w, prev, w, next) < 0
}

/// The direction of an edge in the two forms the metric computations need: scaled by a
/// power of two (exactly) so that its largest component is in `[1, 2)` (products with
/// coordinate differences neither overflow for coordinates up to 1e300 nor underflow down
/// to 1e-300), and the unit inward normal.
#[derive(Clone, Copy, Debug)]
struct Dir {
    ds: Vector,
    nhat: Vector,
}

impl Dir {
    #[inline]
    fn of(p0: &Point, p1: &Point) -> Dir {
        let ds = pow2_scaled(&(p1 - p0));
        // components in [1, 2): no overflow or underflow, no need for hypot
        let len = (ds.x * ds.x + ds.y * ds.y).sqrt();
        Dir {
            ds,
            nhat: Vector::new(-ds.y / len, ds.x / len),
        }
    }
}

#[inline]
fn pow2_scaled(d: &Vector) -> Vector {
    let m = d.x.abs().max(d.y.abs());
    let biased = (m.to_bits() >> 52) & 0x7ff;
    if (1..=2045).contains(&biased) {
        // 2^(1023 - (biased - 1023)): m * s is in [1, 2)
        let s = f64::from_bits((2046 - biased) << 52);
        Vector::new(d.x * s, d.y * s)
    } else if biased == 0 && m > 0.0 {
        // subnormal: scale up exactly first
        let k = f64::from_bits((1023 + 600) << 52);
        pow2_scaled(&Vector::new(d.x * k, d.y * k))
    } else if biased == 2046 {
        let h = 0.5;
        pow2_scaled(&Vector::new(d.x * h, d.y * h))
    } else {
        *d
    }
}

/// The crossing of segment `ab` with the line through `o` perpendicular to `dir` (f64). A
/// coordinate fixed by an axis-parallel edge or ray is copied exactly.
#[inline]
fn crossing_point(a: &Point, b: &Point, o: &Point, dir: &Dir) -> Point {
    let d = &dir.ds;
    let alpha = (a.x - o.x) * d.x + (a.y - o.y) * d.y;
    let beta = (b.x - o.x) * d.x + (b.y - o.y) * d.y;
    let den = alpha - beta;
    let mut x = if !(den != 0.0 && den.is_finite()) {
        Point::new(0.5 * a.x + 0.5 * b.x, 0.5 * a.y + 0.5 * b.y)
    } else {
        let t = alpha / den;
        if t <= 0.5 {
            let t = t.max(0.0);
            Point::new(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t)
        } else {
            let u = (-beta / den).clamp(0.0, 0.5);
            Point::new(b.x + (a.x - b.x) * u, b.y + (a.y - b.y) * u)
        }
    };
    // the ray is vertical when d is horizontal, and so on
    if d.y == 0.0 {
        x.x = o.x;
    } else if d.x == 0.0 {
        x.y = o.y;
    }
    if a.y == b.y {
        x.y = a.y;
    } else if a.x == b.x {
        x.x = a.x;
    }
    x.x = x.x.clamp(a.x.min(b.x), a.x.max(b.x));
    x.y = x.y.clamp(a.y.min(b.y), a.y.max(b.y));
    x
}

/// Distance along the unit inward normal from `o` to `x` (f64).
#[inline]
fn exit_distance(x: &Point, o: &Point, dir: &Dir) -> f64 {
    ((x.x - o.x) * dir.nhat.x + (x.y - o.y) * dir.nhat.y).max(0.0)
}

#[inline]
fn vertex_exit(v: &[Point], k: usize, o: &Point, dir: &Dir) -> NormalExit {
    NormalExit {
        point: v[k],
        edge: k,
        at_vertex: Some(k),
        distance: exit_distance(&v[k], o, dir),
    }
}

#[inline]
fn cross_exit(v: &[Point], m: usize, o: &Point, dir: &Dir) -> NormalExit {
    let n = v.len();
    let x = crossing_point(&v[m], &v[idx(m + 1, n)], o, dir);
    NormalExit {
        point: x,
        edge: m,
        at_vertex: None,
        distance: exit_distance(&x, o, dir),
    }
}

/// The full exit of a compact one (origin `o`, direction of edge `i`).
#[inline]
fn full_exit(v: &[Point], r: ExitRef, o: &Point, dir: &Dir) -> NormalExit {
    match r.at_vertex() {
        Some(k) => vertex_exit(v, k, o, dir),
        None => cross_exit(v, r.edge(), o, dir),
    }
}

fn auto_method(p: &Polygon) -> ExitMethod {
    if p.is_convex() {
        ExitMethod::Sweep
    } else if p.n() < SCAN_BELOW {
        ExitMethod::Scan
    } else {
        ExitMethod::Bvh
    }
}

fn resolve(p: &Polygon, method: ExitMethod) -> Result<ExitMethod> {
    match method {
        ExitMethod::Auto => Ok(auto_method(p)),
        ExitMethod::BinarySearch | ExitMethod::Sweep if !p.is_convex() => Err(Error::NotConvex {
            method: method.name().to_string(),
        }),
        m => Ok(m),
    }
}

// ---------------------------------------------------------------------------------------
// convex polygons

/// Last offset `j` in `[lo, hi)` with `pred(j) >= 0`, given `pred(lo) = lo_sign >= 0` and
/// `pred(hi) < 0` and a monotone predicate; gallops from `guess` when given.
#[inline]
fn gallop(
    lo0: usize,
    lo_sign0: i8,
    hi0: usize,
    guess: Option<usize>,
    mut pred: impl FnMut(usize) -> i8,
) -> (usize, i8) {
    let (mut lo, mut lo_sign, mut hi) = (lo0, lo_sign0, hi0);
    if let Some(g) = guess {
        if g > lo && g < hi {
            let s = pred(g);
            if s >= 0 {
                lo = g;
                lo_sign = s;
                let mut step = 1;
                loop {
                    let nx = lo + step;
                    if nx >= hi {
                        break;
                    }
                    let s = pred(nx);
                    if s >= 0 {
                        lo = nx;
                        lo_sign = s;
                        step <<= 1;
                    } else {
                        hi = nx;
                        break;
                    }
                }
            } else {
                hi = g;
                let mut step = 1;
                loop {
                    if hi - lo <= step {
                        break;
                    }
                    let nx = hi - step;
                    let s = pred(nx);
                    if s >= 0 {
                        lo = nx;
                        lo_sign = s;
                        break;
                    }
                    hi = nx;
                    step <<= 1;
                }
            }
        }
    }
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        let s = pred(mid);
        if s >= 0 {
            lo = mid;
            lo_sign = s;
        } else {
            hi = mid;
        }
    }
    (lo, lo_sign)
}

/// Is the interior angle at vertex `k` of a convex polygon greater than 90 degrees (so
/// that the inward normals of both its edges enter the polygon there)? Exact.
#[inline]
fn obtuse_at(v: &[Point], k: usize) -> bool {
    let n = v.len();
    let prev = &v[idx(k + n - 1, n)];
    let w = &v[k];
    let next = &v[idx(k + 1, n)];
    dsign(w, prev, w, next) < 0
}

/// Compact exit of the normal of edge `i` at `v_i` of a convex polygon (`enters`: the
/// angle at `v_i` is obtuse); `hint` is a vertex index near the expected exit (the previous
/// edge's). Returns the exit and the new hint.
#[inline]
fn convex_left_ref(
    v: &[Point],
    i: usize,
    enters: bool,
    hint: Option<usize>,
) -> (ExitRef, Option<usize>) {
    if !enters {
        return (ExitRef::vertex(i), hint);
    }
    let n = v.len();
    let p0 = &v[i];
    let p1 = &v[idx(i + 1, n)];
    // val(v_{i+j}) = (v_{i+j} - v_i).d: >= 0 for j <= J, < 0 after (j in 1..n-1)
    let guess = hint.map(|h| idx(h + n - i, n));
    let d = (p1.x - p0.x, p1.y - p0.y);
    let (j, s) = gallop(1, 1, n - 1, guess, |j| {
        dsign_hoisted(p0, &v[idx(i + j, n)], d, p0, p1)
    });
    let k = idx(i + j, n);
    let r = if s == 0 {
        ExitRef::vertex(k)
    } else {
        ExitRef::cross(k)
    };
    (r, Some(k))
}

/// Compact exit of the normal of edge `i` at `v_{i+1}` of a convex polygon (see
/// [`convex_left_ref`]).
#[inline]
fn convex_right_ref(
    v: &[Point],
    i: usize,
    enters: bool,
    hint: Option<usize>,
) -> (ExitRef, Option<usize>) {
    let n = v.len();
    if !enters {
        return (ExitRef::vertex(idx(i + 1, n)), hint);
    }
    let p0 = &v[i];
    let p1 = &v[idx(i + 1, n)];
    // val'(v_{i-j}) = (v_{i-j} - v_{i+1}).(v_i - v_{i+1}): >= 0 for j <= J (j in 0..n-2)
    let guess = hint.map(|h| idx(i + n - h, n));
    let d = (p0.x - p1.x, p0.y - p1.y);
    let (j, s) = gallop(0, 1, n - 2, guess, |j| {
        dsign_hoisted(p1, &v[idx(i + n - j, n)], d, p1, p0)
    });
    let k = idx(i + n - j, n);
    let r = if s == 0 {
        ExitRef::vertex(k)
    } else {
        ExitRef::cross(idx(k + n - 1, n))
    };
    (r, Some(k))
}

#[derive(Default)]
struct SweepState {
    hl: Option<usize>,
    hr: Option<usize>,
    /// obtuse_at(k) of the last right exit, reused by the next edge's left exit
    ob: Option<(usize, bool)>,
}

/// Both compact exits of edge `i` (with the sweep state carried between edges).
#[inline]
fn convex_pair(v: &[Point], i: usize, st: &mut SweepState, sweep: bool) -> [ExitRef; 2] {
    let n = v.len();
    let i1 = idx(i + 1, n);
    let ob_l = match st.ob {
        Some((k, b)) if k == i => b,
        _ => obtuse_at(v, i),
    };
    let ob_r = obtuse_at(v, i1);
    st.ob = Some((i1, ob_r));
    let (l, hl) = convex_left_ref(v, i, ob_l, if sweep { st.hl } else { None });
    let (r, hr) = convex_right_ref(v, i, ob_r, if sweep { st.hr } else { None });
    st.hl = hl;
    st.hr = hr;
    [l, r]
}

/// Runs the convex exit search over all edges (in parallel for large n, each job galloping
/// from its own start) and maps each edge's pair of exits with `emit`.
fn convex_map<T: Send>(
    v: &[Point],
    sweep: bool,
    emit: impl Fn(usize, [ExitRef; 2]) -> T + Sync,
) -> Vec<T> {
    let n = v.len();
    if n < 2 * PAR_MIN_LEN {
        let mut st = SweepState::default();
        (0..n)
            .map(|i| emit(i, convex_pair(v, i, &mut st, sweep)))
            .collect()
    } else {
        (0..n)
            .into_par_iter()
            .with_min_len(PAR_MIN_LEN)
            .map_init(SweepState::default, |st, i| {
                emit(i, convex_pair(v, i, st, sweep))
            })
            .collect()
    }
}

/// The full exits of edge `i` from its compact ones.
#[inline]
fn full_pair(v: &[Point], i: usize, r: [ExitRef; 2]) -> (NormalExit, NormalExit) {
    let n = v.len();
    let (p0, p1) = (&v[i], &v[idx(i + 1, n)]);
    let dir = Dir::of(p0, p1);
    (full_exit(v, r[0], p0, &dir), full_exit(v, r[1], p1, &dir))
}

fn convex_exits(v: &[Point], sweep: bool) -> Vec<(NormalExit, NormalExit)> {
    convex_map(v, sweep, |i, r| full_pair(v, i, r))
}

/// Single convex exit by binary search.
fn convex_exit(v: &[Point], i: usize, from_end: bool) -> NormalExit {
    let n = v.len();
    let (p0, p1) = (&v[i], &v[idx(i + 1, n)]);
    let dir = Dir::of(p0, p1);
    if from_end {
        let (r, _) = convex_right_ref(v, i, obtuse_at(v, idx(i + 1, n)), None);
        full_exit(v, r, p1, &dir)
    } else {
        let (r, _) = convex_left_ref(v, i, obtuse_at(v, i), None);
        full_exit(v, r, p0, &dir)
    }
}

/// Outline of a convex shadow: `v_i, v_{i+1}, exit_right, chain, exit_left`.
fn convex_shadow(v: &[Point], i: usize, l: NormalExit, r: NormalExit) -> Shadow {
    let n = v.len();
    let count = (l.edge + n - r.edge) % n;
    let mut out: Vec<Point> = Vec::with_capacity(count + 4);
    out.push(v[i]);
    push_dedup(&mut out, v[idx(i + 1, n)]);
    push_dedup(&mut out, r.point);
    // chain: v_{a+1} .. v_b, a = r.edge, b = l.edge
    let mut k = idx(r.edge + 1, n);
    for _ in 0..count {
        push_dedup(&mut out, v[k]);
        k = idx(k + 1, n);
    }
    push_dedup(&mut out, l.point);
    close_dedup(&mut out);
    Shadow {
        edge: i,
        exit_left: l,
        exit_right: r,
        vertices: out,
    }
}

#[inline]
fn push_dedup(out: &mut Vec<Point>, p: Point) {
    if out.last() != Some(&p) {
        out.push(p);
    }
}

#[inline]
fn close_dedup(out: &mut Vec<Point>) {
    while out.len() > 1 && out.last() == out.first() {
        out.pop();
    }
}

// ---------------------------------------------------------------------------------------
// general simple polygons

/// How a vertex lying exactly on a normal line is treated.
#[derive(Clone, Copy, PartialEq, Eq)]
enum VertexRule {
    /// The literal ray: an exit iff the ray does not continue into the closed polygon there
    /// (the direction is outside the closed interior cone of the vertex).
    Cone,
    /// The ray shifted infinitesimally towards `v_i` (the left limit, for outlines): an exit
    /// iff the vertex's outgoing edge goes towards `v_i`'s side.
    LeftOut,
}

/// An exit event on a normal line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ev {
    Vertex(usize),
    Cross(usize),
}

struct General<'a> {
    v: &'a [Point],
    n: usize,
    bvh: Option<Bvh>,
    margin: f64,
    bb_min: Point,
    bb_max: Point,
}

/// A normal line of edge `i` through vertex `o`, with its f64 frame for pruning.
struct Line {
    /// the base edge i (its own crossing is at height 0, never an event)
    base: usize,
    op: Point,
    p0: Point,
    p1: Point,
    dir: Dir,
    d_len: f64,
    t: Vector,
    nn: Vector,
    u_o: f64,
    rule: VertexRule,
}

impl<'a> General<'a> {
    fn new(v: &'a [Point], with_bvh: bool) -> Self {
        let n = v.len();
        let mut bb_min = v[0];
        let mut bb_max = v[0];
        for p in v {
            bb_min.x = bb_min.x.min(p.x);
            bb_min.y = bb_min.y.min(p.y);
            bb_max.x = bb_max.x.max(p.x);
            bb_max.y = bb_max.y.max(p.y);
        }
        let scale = bb_min
            .x
            .abs()
            .max(bb_min.y.abs())
            .max(bb_max.x.abs())
            .max(bb_max.y.abs())
            + (bb_max - bb_min).norm();
        let margin = PRUNE_MARGIN_REL * scale + 1e-300;
        let bvh = if with_bvh {
            let leaves: Vec<Aabb> = (0..n)
                .map(|m| {
                    let a = &v[m];
                    let b = &v[idx(m + 1, n)];
                    Aabb::new(
                        Point::new(a.x.min(b.x), a.y.min(b.y)),
                        Point::new(a.x.max(b.x), a.y.max(b.y)),
                    )
                })
                .collect();
            Some(Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves))
        } else {
            None
        };
        General {
            v,
            n,
            bvh,
            margin,
            bb_min,
            bb_max,
        }
    }

    /// Visits the edges whose boxes pass `node_ok` (conservatively), calling `leaf` on each.
    fn visit(
        &self,
        mut node_ok: impl FnMut(&Point, &Point, &Self) -> bool,
        mut leaf: impl FnMut(usize, &Self),
    ) {
        // `node_ok` and `leaf` may share the caller's state through `Cell`s
        match &self.bvh {
            Some(bvh) => bvh.traverse(|node| {
                let (mn, mx) = (node.mins(), node.maxs());
                if !node_ok(&mn, &mx, self) {
                    return TraversalAction::Prune;
                }
                if let Some(m) = node.leaf_data() {
                    leaf(m as usize, self);
                }
                TraversalAction::Continue
            }),
            None => {
                for m in 0..self.n {
                    let a = &self.v[m];
                    let b = &self.v[idx(m + 1, self.n)];
                    let mn = Point::new(a.x.min(b.x), a.y.min(b.y));
                    let mx = Point::new(a.x.max(b.x), a.y.max(b.y));
                    if node_ok(&mn, &mx, self) {
                        leaf(m, self);
                    }
                }
            }
        }
    }

    fn line(&self, i: usize, o: usize, rule: VertexRule) -> Line {
        let p0 = self.v[i];
        let p1 = self.v[idx(i + 1, self.n)];
        let d = p1 - p0;
        let len = d.x.hypot(d.y);
        let t = d / len;
        let nn = Vector::new(-t.y, t.x);
        let op = self.v[o];
        Line {
            base: i,
            op,
            p0,
            p1,
            dir: Dir::of(&p0, &p1),
            d_len: len,
            t,
            nn,
            u_o: (op - p0).dot(&t),
            rule,
        }
    }

    /// Exit event test of vertex `m` lying on the line (above the base is checked by the
    /// caller).
    fn vertex_is_exit(&self, ln: &Line, m: usize) -> bool {
        let n = self.n;
        let z = &self.v[m];
        let next = &self.v[idx(m + 1, n)];
        match ln.rule {
            VertexRule::LeftOut => dsign(z, next, &ln.p0, &ln.p1) < 0,
            VertexRule::Cone => {
                let prev = &self.v[(m + n - 1) % n];
                let sn = dsign(z, next, &ln.p0, &ln.p1);
                let sp = dsign(z, prev, &ln.p0, &ln.p1);
                let inside = if predicates::orient(prev, z, next) > 0 {
                    sn >= 0 && sp <= 0
                } else {
                    !(sp > 0 && sn < 0)
                };
                !inside
            }
        }
    }

    /// Is event `e1` strictly before (closer to the base than) `e2`? Exact.
    fn before(&self, ln: &Line, e1: Ev, e2: Ev) -> bool {
        let n = self.n;
        let v = self.v;
        match (e1, e2) {
            (Ev::Vertex(a), Ev::Vertex(b)) => csign(&ln.p0, &ln.p1, &v[b], &v[a]) < 0,
            (Ev::Cross(m), Ev::Vertex(z)) => self.cross_vs_point(ln, m, &v[z]) < 0,
            (Ev::Vertex(z), Ev::Cross(m)) => self.cross_vs_point(ln, m, &v[z]) > 0,
            (Ev::Cross(m1), Ev::Cross(m2)) => {
                let (a1, b1) = (&v[m1], &v[idx(m1 + 1, n)]);
                let (a2, b2) = (&v[m2], &v[idx(m2 + 1, n)]);
                let s1 = dsign(&ln.op, a1, &ln.p0, &ln.p1);
                let s2 = dsign(&ln.op, a2, &ln.p0, &ln.p1);
                let x = pack([&ln.op, &ln.p0, &ln.p1, a1, b1, a2, b2]);
                exact_sign!(cross_cross, &x) * s1 * s2 < 0
            }
        }
    }

    /// sign det(d, x - r) for the crossing x of edge m with the line (edge m crosses it
    /// properly).
    fn cross_vs_point(&self, ln: &Line, m: usize, r: &Point) -> i8 {
        let a = &self.v[m];
        let b = &self.v[idx(m + 1, self.n)];
        let sa = dsign(&ln.op, a, &ln.p0, &ln.p1);
        let x = pack([&ln.op, &ln.p0, &ln.p1, a, b, r]);
        exact_sign!(cross_pos, &x) * sa
    }

    #[inline]
    fn s_of(&self, ln: &Line, x: &Point) -> f64 {
        (x - ln.p0).dot(&ln.nn)
    }

    /// The first exit event strictly above the base line of edge `i` on the line through
    /// vertex `o` perpendicular to `e_i`.
    fn first_event(&self, ln: &Line) -> Option<Ev> {
        let n = self.n;
        let v = self.v;
        let m_ = self.margin;
        // the largest s inside the bounding box
        let corners = [
            self.bb_min,
            self.bb_max,
            Point::new(self.bb_min.x, self.bb_max.y),
            Point::new(self.bb_max.x, self.bb_min.y),
        ];
        let s_box = corners
            .iter()
            .map(|c| self.s_of(ln, c))
            .fold(f64::NEG_INFINITY, f64::max);
        let base = ln.p0 + ln.t * ln.u_o;
        // the best event so far with an enclosure of its position det(d, x - p0)
        let best: std::cell::Cell<Option<(Ev, Interval)>> = std::cell::Cell::new(None);
        let inv_len = 1.0 / ln.d_len;
        // lower bound of s over the part of the box on the line (None: the box misses the
        // segment base .. base + lim nn of the line); conservative by the margin
        let box_s = |mn: &Point, mx: &Point, lim: f64| -> Option<f64> {
            let top = base + ln.nn * lim;
            if mx.x < base.x.min(top.x) - m_
                || mn.x > base.x.max(top.x) + m_
                || mx.y < base.y.min(top.y) - m_
                || mn.y > base.y.max(top.y) + m_
            {
                return None;
            }
            let c = Point::new(0.5 * (mn.x + mx.x), 0.5 * (mn.y + mx.y)) - ln.p0;
            let h = Vector::new(0.5 * (mx.x - mn.x), 0.5 * (mx.y - mn.y));
            let cu = c.dot(&ln.t);
            let ru = h.x * ln.t.x.abs() + h.y * ln.t.y.abs();
            if (cu - ln.u_o).abs() > ru + m_ {
                return None;
            }
            let cs = c.dot(&ln.nn);
            let rs = h.x * ln.nn.x.abs() + h.y * ln.nn.y.abs();
            if cs + rs < -m_ || cs - rs > lim + m_ {
                return None;
            }
            Some(cs - rs - m_)
        };
        // exact classification of one edge; updates `best`, returns an upper bound of the
        // f64 position s of its candidate event
        let leaf = |m: usize| -> Option<f64> {
            if m == ln.base {
                return None;
            }
            let a = &v[m];
            let b = &v[idx(m + 1, n)];
            let sa = dsign(&ln.op, a, &ln.p0, &ln.p1);
            let sb = dsign(&ln.op, b, &ln.p0, &ln.p1);
            let mut cand: Option<(Ev, Interval)> = None;
            if sa == 0 && predicates::orient(&ln.p0, &ln.p1, a) > 0 && self.vertex_is_exit(ln, m) {
                cand = Some((Ev::Vertex(m), vertex_position(&ln.p0, &ln.p1, a)));
            }
            if sa * sb < 0 {
                let pos = cross_position(&ln.op, &ln.p0, &ln.p1, a, b);
                let above = match pos {
                    Some(iv) if iv.lo > 0.0 => true,
                    Some(iv) if iv.hi < 0.0 => false,
                    _ => {
                        let x = pack([&ln.op, &ln.p0, &ln.p1, a, b, &ln.p0]);
                        exact_sign!(cross_pos, &x) * sa > 0
                    }
                };
                if above {
                    let iv = pos.unwrap_or(Interval {
                        lo: f64::NEG_INFINITY,
                        hi: f64::INFINITY,
                    });
                    cand = Some((Ev::Cross(m), iv));
                }
            }
            let (e, iv) = cand?;
            let take = match best.get() {
                None => true,
                Some((_, biv)) if iv.hi < biv.lo => true,
                Some((_, biv)) if iv.lo > biv.hi => false,
                Some((b_ev, _)) => self.before(ln, e, b_ev),
            };
            if take {
                best.set(Some((e, iv)));
            }
            let hi = if iv.hi.is_finite() {
                iv.hi * inv_len
            } else {
                let x = match e {
                    Ev::Vertex(k) => v[k],
                    Ev::Cross(m) => crossing_point(&v[m], &v[idx(m + 1, n)], &ln.op, &ln.dir),
                };
                self.s_of(ln, &x)
            };
            Some(hi)
        };
        match &self.bvh {
            Some(bvh) => {
                // best-first: nearer boxes first, pruned above the best candidate found
                let _ = bvh.find_best(
                    f64::INFINITY,
                    |node, best_cost| {
                        let lim = if best_cost.is_finite() {
                            best_cost
                        } else {
                            s_box + m_
                        };
                        box_s(&node.mins(), &node.maxs(), lim).unwrap_or(f64::MAX)
                    },
                    |m, _| leaf(m as usize).map(|s| s + m_),
                );
            }
            None => {
                let mut lim = s_box + m_;
                for m in 0..n {
                    let a = &v[m];
                    let b = &v[idx(m + 1, n)];
                    let mn = Point::new(a.x.min(b.x), a.y.min(b.y));
                    let mx = Point::new(a.x.max(b.x), a.y.max(b.y));
                    if box_s(&mn, &mx, lim).is_some() {
                        if let Some(s) = leaf(m) {
                            lim = lim.min(s + m_);
                        }
                    }
                }
            }
        }
        best.get().map(|(e, _)| e)
    }

    fn event_exit(&self, ln: &Line, e: Ev) -> NormalExit {
        match e {
            Ev::Vertex(k) => vertex_exit(self.v, k, &ln.op, &ln.dir),
            Ev::Cross(m) => cross_exit(self.v, m, &ln.op, &ln.dir),
        }
    }

    /// Def 3.1's exit of the normal of edge `i` at `v_i` or `v_{i+1}`.
    fn literal_exit(&self, i: usize, from_end: bool) -> NormalExit {
        let o = if from_end { idx(i + 1, self.n) } else { i };
        let ln = self.line(i, o, VertexRule::Cone);
        if !enters(self.v, i, from_end) {
            return vertex_exit(self.v, o, &ln.op, &ln.dir);
        }
        match self.first_event(&ln) {
            Some(e) => self.event_exit(&ln, e),
            None => {
                debug_assert!(false, "a normal ray entering the polygon must leave it");
                vertex_exit(self.v, o, &ln.op, &ln.dir)
            }
        }
    }

    /// The highest-`u` vertex strictly inside the region below the piece of edge `k`
    /// between the normal lines through `rb` (right) and through `v_{k+1}` (left, or the
    /// line through `v_i` when `clipped`), strictly above the base line of edge `i`.
    fn intruder(&self, i: usize, k: usize, rb: usize, clipped: bool) -> Option<usize> {
        let n = self.n;
        let v = self.v;
        let p0 = v[i];
        let p1 = v[idx(i + 1, n)];
        let d = p1 - p0;
        let t = d / d.x.hypot(d.y);
        let nn = Vector::new(-t.y, t.x);
        let a = v[k];
        let w = v[idx(k + 1, n)];
        let r = v[rb];
        let u_hi = (r - p0).dot(&t);
        let u_lo = if clipped { 0.0 } else { (w - p0).dot(&t) };
        let s_hi = (a - p0).dot(&nn).max((w - p0).dot(&nn));
        let m_ = self.margin;
        let corners = [
            p0 + t * u_lo,
            p0 + t * u_hi,
            p0 + t * u_lo + nn * s_hi,
            p0 + t * u_hi + nn * s_hi,
        ];
        let (mut wx0, mut wy0, mut wx1, mut wy1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for c in &corners {
            wx0 = wx0.min(c.x);
            wy0 = wy0.min(c.y);
            wx1 = wx1.max(c.x);
            wy1 = wy1.max(c.y);
        }
        let best: std::cell::Cell<Option<usize>> = std::cell::Cell::new(None);
        self.visit(
            |mn, mx, _| {
                if mx.x < wx0 - m_ || mn.x > wx1 + m_ || mx.y < wy0 - m_ || mn.y > wy1 + m_ {
                    return false;
                }
                let c = Point::new(0.5 * (mn.x + mx.x), 0.5 * (mn.y + mx.y)) - p0;
                let h = Vector::new(0.5 * (mx.x - mn.x), 0.5 * (mx.y - mn.y));
                let cu = c.dot(&t);
                let ru = h.x * t.x.abs() + h.y * t.y.abs();
                if cu + ru < u_lo - m_ || cu - ru > u_hi + m_ {
                    return false;
                }
                let cs = c.dot(&nn);
                let rs = h.x * nn.x.abs() + h.y * nn.y.abs();
                !(cs + rs < -m_ || cs - rs > s_hi + m_)
            },
            |m, _| {
                if m == k || m == idx(k + 1, n) {
                    return;
                }
                let z = &v[m];
                let inside = predicates::orient(&p0, &p1, z) > 0
                    && predicates::orient(&a, &w, z) > 0
                    && dsign(z, &r, &p0, &p1) > 0
                    && if clipped {
                        dsign(&p0, z, &p0, &p1) > 0
                    } else {
                        dsign(&w, z, &p0, &p1) > 0
                    };
                if inside {
                    let better = match best.get() {
                        None => true,
                        Some(b) => dsign(&v[b], z, &p0, &p1) > 0,
                    };
                    if better {
                        best.set(Some(m));
                    }
                }
            },
        );
        best.get()
    }

    /// The outline of the regularised shadow of edge `i` (see [`Shadow`]).
    fn trace_outline(&self, i: usize) -> Vec<Point> {
        let n = self.n;
        let v = self.v;
        let i1 = idx(i + 1, n);
        let p0 = v[i];
        let p1 = v[i1];
        let dir = Dir::of(&p0, &p1);
        let mut out = vec![p0, p1];
        // current state: a point on edge k (heading towards v_i's side), the vertex rb whose
        // normal line the point is on
        let start_line = |o: usize| -> Option<(Ev, Point)> {
            let ln = self.line(i, o, VertexRule::LeftOut);
            self.first_event(&ln).map(|e| {
                let x = self.event_exit(&ln, e).point;
                (e, x)
            })
        };
        let strictly_acute = predicates::orient(&p0, &p1, &v[idx(i + 2, n)]) > 0
            && dsign(&p1, &p0, &p1, &v[idx(i + 2, n)]) > 0;
        let mut k;
        let mut rb;
        if strictly_acute {
            k = i1;
            rb = i1;
        } else {
            match start_line(i1) {
                Some((e, x)) => {
                    push_dedup(&mut out, x);
                    k = match e {
                        Ev::Vertex(z) => z,
                        Ev::Cross(m) => m,
                    };
                    rb = i1;
                }
                None => {
                    debug_assert!(false, "no exit above the base");
                    return out;
                }
            }
        }
        let mut steps = 0usize;
        loop {
            steps += 1;
            if steps > 4 * n + 16 {
                debug_assert!(false, "outline trace did not terminate");
                break;
            }
            let k1 = idx(k + 1, n);
            let w = v[k1];
            if dsign(&v[k], &w, &p0, &p1) >= 0 {
                debug_assert!(false, "outline piece does not run towards v_i");
                break;
            }
            let clipped = dsign(&p0, &w, &p0, &p1) <= 0;
            if let Some(z) = self.intruder(i, k, rb, clipped) {
                // the envelope drops at the normal line through z
                push_dedup(&mut out, crossing_point(&v[k], &w, &v[z], &dir));
                match start_line(z) {
                    Some((e, x)) => {
                        push_dedup(&mut out, x);
                        k = match e {
                            Ev::Vertex(q) => q,
                            Ev::Cross(m) => m,
                        };
                        rb = z;
                        continue;
                    }
                    None => {
                        debug_assert!(false, "no exit on an intruder's line");
                        break;
                    }
                }
            }
            if clipped {
                let q0 = if dsign(&p0, &w, &p0, &p1) == 0 {
                    w
                } else {
                    crossing_point(&v[k], &w, &p0, &dir)
                };
                push_dedup(&mut out, q0);
                break;
            }
            push_dedup(&mut out, w);
            match start_line(k1) {
                Some((e, x)) => {
                    push_dedup(&mut out, x);
                    k = match e {
                        Ev::Vertex(q) => q,
                        Ev::Cross(m) => m,
                    };
                    rb = k1;
                }
                None => {
                    debug_assert!(false, "no exit on a vertex's line");
                    break;
                }
            }
        }
        close_dedup(&mut out);
        out
    }
}

fn refs_impl(p: &Polygon, method: ExitMethod) -> Vec<[ExitRef; 2]> {
    let v = p.vertices();
    match method {
        ExitMethod::Sweep | ExitMethod::Auto => convex_map(v, true, |_, r| r),
        ExitMethod::BinarySearch => convex_map(v, false, |_, r| r),
        ExitMethod::Bvh | ExitMethod::Scan => exits_impl(p, method)
            .iter()
            .map(|(l, r)| [ExitRef::of(l), ExitRef::of(r)])
            .collect(),
    }
}

fn exits_impl(p: &Polygon, method: ExitMethod) -> Vec<(NormalExit, NormalExit)> {
    let v = p.vertices();
    match method {
        ExitMethod::Sweep | ExitMethod::Auto => convex_exits(v, true),
        ExitMethod::BinarySearch => convex_exits(v, false),
        ExitMethod::Bvh | ExitMethod::Scan => {
            let g = General::new(v, method == ExitMethod::Bvh);
            let one = |i: usize| (g.literal_exit(i, false), g.literal_exit(i, true));
            if v.len() < 256 {
                (0..v.len()).map(one).collect()
            } else {
                (0..v.len())
                    .into_par_iter()
                    .with_min_len(64)
                    .map(one)
                    .collect()
            }
        }
    }
}

fn shadows_impl(p: &Polygon, method: ExitMethod) -> Vec<Shadow> {
    let v = p.vertices();
    match method {
        ExitMethod::Sweep | ExitMethod::BinarySearch | ExitMethod::Auto => {
            convex_map(v, method != ExitMethod::BinarySearch, |i, r| {
                let (l, rt) = full_pair(v, i, r);
                convex_shadow(v, i, l, rt)
            })
        }
        ExitMethod::Bvh | ExitMethod::Scan => {
            let g = General::new(v, method == ExitMethod::Bvh);
            let one = |i: usize| Shadow {
                edge: i,
                exit_left: g.literal_exit(i, false),
                exit_right: g.literal_exit(i, true),
                vertices: g.trace_outline(i),
            };
            if v.len() < 64 {
                (0..v.len()).map(one).collect()
            } else {
                (0..v.len())
                    .into_par_iter()
                    .with_min_len(16)
                    .map(one)
                    .collect()
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// extended shadow polygon

/// An exit inserted on an edge: its source (exit `side` of edge `dir`), its f64 point and
/// an enclosure of its parameter on the edge.
#[derive(Clone, Copy)]
struct Ins {
    edge: usize,
    origin: usize,
    dir: usize,
    t: Interval,
    point: Point,
}

/// Enclosure of `t = alpha / (alpha - beta)`, the crossing parameter on `ab` of the line
/// through `o` perpendicular to `ds` (a power-of-two multiple of `p1 - p0` computed in f64),
/// from a static forward error bound: `alpha` and `beta` are evaluated as in [`dsign`]
/// (error below `FILTER_REL` times the sum of the absolute products), and with `|t| <= 1`,
/// `|t - alpha^/D^| <= (e_alpha + e_D) / |D^|`. The whole `[0, 1]` when undecided.
#[inline]
fn param_enclosure(a: &Point, b: &Point, o: &Point, ds: &Vector) -> Interval {
    let (ax, ay) = ((a.x - o.x) * ds.x, (a.y - o.y) * ds.y);
    let (bx, by) = ((b.x - o.x) * ds.x, (b.y - o.y) * ds.y);
    let alpha = ax + ay;
    let beta = bx + by;
    let e_a = (ax.abs() + ay.abs()) * FILTER_REL + 1e-300;
    let e_b = (bx.abs() + by.abs()) * FILTER_REL + 1e-300;
    let den = alpha - beta;
    let e_d = e_a + e_b + den.abs() * (2.0 * f64::EPSILON);
    let whole = Interval { lo: 0.0, hi: 1.0 };
    // (NaN fails every comparison: undecided)
    if den.abs().partial_cmp(&e_d) != Some(std::cmp::Ordering::Greater)
        || !den.is_finite()
        || !alpha.is_finite()
    {
        return whole;
    }
    let t = alpha / den;
    let et = (e_a + e_d) / den.abs() * (1.0 + 8.0 * f64::EPSILON) + 2.0 * f64::EPSILON;
    if !et.is_finite() {
        return whole;
    }
    Interval {
        lo: (t - et).max(0.0),
        hi: (t + et).min(1.0),
    }
}

fn exact_param(v: &[Point], r: &Ins) -> Rational {
    let n = v.len();
    let q = rational_from_f64;
    let (a, b) = (&v[r.edge], &v[idx(r.edge + 1, n)]);
    let o = &v[r.origin];
    let (p0, p1) = (&v[r.dir], &v[idx(r.dir + 1, n)]);
    let dx = q(p1.x) - q(p0.x);
    let dy = q(p1.y) - q(p0.y);
    let alpha = (q(a.x) - q(o.x)) * dx.clone() + (q(a.y) - q(o.y)) * dy.clone();
    let beta = (q(b.x) - q(o.x)) * dx + (q(b.y) - q(o.y)) * dy;
    alpha.clone() / (alpha - beta)
}

fn exact_point_rounded(v: &[Point], r: &Ins) -> Point {
    let n = v.len();
    let q = rational_from_f64;
    let t = exact_param(v, r);
    let (a, b) = (&v[r.edge], &v[idx(r.edge + 1, n)]);
    let x = q(a.x) + t.clone() * (q(b.x) - q(a.x));
    let y = q(a.y) + t * (q(b.y) - q(a.y));
    Point::new(
        x.to_f64().unwrap_or(r.point.x),
        y.to_f64().unwrap_or(r.point.y),
    )
}

/// Exact order of two inserted points on the same edge.
fn cmp_on_edge(v: &[Point], r1: &Ins, r2: &Ins) -> std::cmp::Ordering {
    let n = v.len();
    let (a, b) = (&v[r1.edge], &v[idx(r1.edge + 1, n)]);
    let (o1, p1, q1) = (&v[r1.origin], &v[r1.dir], &v[idx(r1.dir + 1, n)]);
    let (o2, p2, q2) = (&v[r2.origin], &v[r2.dir], &v[idx(r2.dir + 1, n)]);
    let s1 = dsign(o1, a, p1, q1);
    let s2 = dsign(o2, a, p2, q2);
    let x = pack([a, b, o1, p1, q1, o2, p2, q2]);
    (exact_sign!(on_edge_order, &x) * s1 * s2).cmp(&0)
}

/// Enclosure of the coordinates of an inserted point: `a + t (b - a)` for `t` in the
/// parameter enclosure, padded by the rounding of the f64 evaluation.
#[inline]
fn point_enclosure(v: &[Point], r: &Ins) -> [Interval; 2] {
    let n = v.len();
    let (a, b) = (&v[r.edge], &v[idx(r.edge + 1, n)]);
    let one = |a: f64, b: f64| {
        let d = b - a;
        let (x0, x1) = (r.t.lo * d, r.t.hi * d);
        let pad = (a.abs() + d.abs()) * (3.0 * f64::EPSILON) + 1e-300;
        Interval {
            lo: a + x0.min(x1) - pad,
            hi: a + x0.max(x1) + pad,
        }
    };
    [one(a.x, b.x), one(a.y, b.y)]
}

/// Can the exact values enclosed by `p` and `q` round to the same float?
#[inline]
fn may_round_same(p: &Interval, q: &Interval) -> bool {
    !(p.hi.next_up().next_up() < q.lo || q.hi.next_up().next_up() < p.lo)
}

/// One vertex of the extended polygon while it is assembled: the original vertex or the
/// inserted exit, with the enclosure of its exact coordinates.
#[derive(Clone, Copy)]
struct Slot {
    ins: Option<Ins>,
    enc: [Interval; 2],
}

fn build_extended(v: &[Point], refs: &[[ExitRef; 2]]) -> ExtendedShadowPolygon {
    let n = v.len();
    // bucket the inserted exits by edge (counting sort): src = 2 i + side
    let mut start = vec![0usize; n + 1];
    for r in refs {
        for e in r {
            if e.at_vertex().is_none() {
                start[e.edge() + 1] += 1;
            }
        }
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    let total_ins = start[n];
    let mut fill = start.clone();
    let mut src = vec![0usize; total_ins];
    for (i, r) in refs.iter().enumerate() {
        for (side, e) in r.iter().enumerate() {
            if e.at_vertex().is_none() {
                src[fill[e.edge()]] = 2 * i + side;
                fill[e.edge()] += 1;
            }
        }
    }
    drop(fill);
    let cap = n + total_ins;
    let mut vertices = Vec::with_capacity(cap);
    let mut parent_edge = Vec::with_capacity(cap);
    let mut inserted = Vec::with_capacity(cap);
    let mut original = Vec::with_capacity(cap);
    let mut flagged = Vec::with_capacity(cap);
    let mut bucket: Vec<Ins> = Vec::new();
    // the previous slot (for the neighbour test) and the first one (for the wrap-around)
    let mut prev: Option<Slot> = None;
    let mut first: Option<Slot> = None;
    let mut rounded_fix: Vec<(usize, Point)> = Vec::new();
    let mut push = |slot: Slot,
                    edge: usize,
                    vertices: &mut Vec<Point>,
                    flagged: &mut Vec<bool>,
                    prev: &mut Option<Slot>| {
        let k = vertices.len();
        let p = match &slot.ins {
            Some(r) => Point::new(
                r.point.x.clamp(slot.enc[0].lo, slot.enc[0].hi),
                r.point.y.clamp(slot.enc[1].lo, slot.enc[1].hi),
            ),
            None => v[edge],
        };
        vertices.push(p);
        flagged.push(false);
        if let Some(q) = prev {
            if neighbours_round_same(v, q, &slot, k - 1, k, &mut rounded_fix) {
                flagged[k - 1] = true;
                flagged[k] = true;
            }
        }
        *prev = Some(slot);
    };
    for k in 0..n {
        let vs = Slot {
            ins: None,
            enc: [Interval::point(v[k].x), Interval::point(v[k].y)],
        };
        if first.is_none() {
            first = Some(vs);
        }
        push(vs, k, &mut vertices, &mut flagged, &mut prev);
        parent_edge.push(k);
        inserted.push(false);
        original.push(Some(k));
        // this edge's inserted exits, sorted exactly, exact duplicates merged
        bucket.clear();
        let (a, b) = (&v[k], &v[idx(k + 1, n)]);
        for &sc in &src[start[k]..start[k + 1]] {
            let (i, side) = (sc / 2, sc % 2);
            let origin = if side == 0 { i } else { idx(i + 1, n) };
            let (p0, p1) = (&v[i], &v[idx(i + 1, n)]);
            let dir = Dir {
                ds: pow2_scaled(&(p1 - p0)),
                nhat: Vector::zeros(),
            };
            bucket.push(Ins {
                edge: k,
                origin,
                dir: i,
                t: param_enclosure(a, b, &v[origin], &dir.ds),
                point: crossing_point(a, b, &v[origin], &dir),
            });
        }
        if bucket.len() > 1 {
            bucket.sort_unstable_by(|x, y| x.t.lo.total_cmp(&y.t.lo));
            let mut s0 = 0;
            while s0 < bucket.len() {
                let mut e0 = s0 + 1;
                let mut hi = bucket[s0].t.hi;
                while e0 < bucket.len() && bucket[e0].t.lo <= hi {
                    hi = hi.max(bucket[e0].t.hi);
                    e0 += 1;
                }
                if e0 - s0 > 1 {
                    bucket[s0..e0].sort_by(|x, y| cmp_on_edge(v, x, y));
                }
                s0 = e0;
            }
        }
        let mut last: Option<Ins> = None;
        for r in &bucket {
            if let Some(l) = &last {
                if r.t.lo <= l.t.hi && cmp_on_edge(v, l, r) == std::cmp::Ordering::Equal {
                    continue;
                }
            }
            last = Some(*r);
            let slot = Slot {
                ins: Some(*r),
                enc: point_enclosure(v, r),
            };
            push(slot, k, &mut vertices, &mut flagged, &mut prev);
            parent_edge.push(k);
            inserted.push(true);
            original.push(None);
        }
    }
    // the wrap-around neighbours
    let m = vertices.len();
    if let (Some(q), Some(f)) = (prev, first) {
        if m > 1 && neighbours_round_same(v, &q, &f, m - 1, 0, &mut rounded_fix) {
            flagged[m - 1] = true;
            flagged[0] = true;
        }
    }
    for (k, p) in rounded_fix {
        vertices[k] = p;
    }
    ExtendedShadowPolygon {
        vertices,
        parent_edge,
        inserted,
        flagged,
        original,
    }
}

/// Do two neighbouring vertices (exactly distinct) have the same correctly rounded f64
/// coordinates? Decided from the enclosures, exactly when they cannot tell; the correctly
/// rounded coordinates of inserted points computed on the way are recorded in `fix`.
fn neighbours_round_same(
    v: &[Point],
    a: &Slot,
    b: &Slot,
    ka: usize,
    kb: usize,
    fix: &mut Vec<(usize, Point)>,
) -> bool {
    if a.ins.is_none() && b.ins.is_none() {
        return false;
    }
    if !(may_round_same(&a.enc[0], &b.enc[0]) && may_round_same(&a.enc[1], &b.enc[1])) {
        return false;
    }
    let mut round = |s: &Slot, k: usize| -> Point {
        match &s.ins {
            Some(r) => {
                if let Some((_, p)) = fix.iter().rev().take(2).find(|(j, _)| *j == k) {
                    return *p;
                }
                let p = exact_point_rounded(v, r);
                fix.push((k, p));
                p
            }
            None => Point::new(s.enc[0].lo, s.enc[1].lo),
        }
    };
    round(a, ka) == round(b, kb)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(c: &[[f64; 2]]) -> Polygon {
        Polygon::new(c).unwrap()
    }

    #[test]
    fn acute_and_right_vertices_exit_at_once() {
        let p = poly(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]);
        for (i, (l, r)) in normal_exits(&p).iter().enumerate() {
            assert_eq!(l.at_vertex, Some(i));
            assert_eq!(r.at_vertex, Some((i + 1) % 3));
            assert_eq!((l.distance, r.distance), (0.0, 0.0));
        }
        let sq = poly(&[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]);
        let s = edge_shadow(&sq, 1);
        assert_eq!(s.exit_left.at_vertex, Some(1));
        assert_eq!(s.exit_right.at_vertex, Some(2));
        assert_eq!(s.vertices.len(), 4);
        assert_eq!(s.vertices[0], Point::new(2.0, 0.0));
    }

    #[test]
    fn obtuse_triangle_normal_crosses_opposite_edge() {
        // obtuse at v_0 = (0, 0): the normal of e_0 at v_0 is the y axis, exits on e_1
        let p = poly(&[[0.0, 0.0], [4.0, 0.0], [-1.0, 2.0]]);
        let e = normal_exit(&p, 0, false);
        assert_eq!((e.edge, e.at_vertex), (1, None));
        // line from (4,0) to (-1,2) at x = 0: y = 1.6
        assert!((e.point.y - 1.6).abs() < 1e-15 && e.point.x == 0.0);
        assert!((e.distance - 1.6).abs() < 1e-15);
        assert_eq!(e, normal_exits_with(&p, ExitMethod::Scan).unwrap()[0].0);
    }

    #[test]
    fn spec5_quadrilateral_exit_exactly_at_vertex() {
        let p = poly(&[[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 3.0]]);
        let r = normal_exit(&p, 0, true);
        assert_eq!(r.at_vertex, Some(3));
        assert_eq!(r.point, Point::new(1.0, 3.0));
        let x = extended_shadow_polygon(&p);
        assert_eq!(
            x.vertices
                .iter()
                .filter(|q| **q == Point::new(1.0, 3.0))
                .count(),
            1
        );
        for m in [ExitMethod::BinarySearch, ExitMethod::Bvh, ExitMethod::Scan] {
            assert_eq!(normal_exits_with(&p, m).unwrap(), normal_exits(&p));
        }
    }

    #[test]
    fn filters_agree_with_predicates() {
        let pts = [
            Point::new(0.1, 0.2),
            Point::new(0.3, 0.6),
            Point::new(1e-310, 0.0),
            Point::new(0.0, 3e-310),
            Point::new(1e300, -1e300),
            Point::new(-1e300, 1e300),
            Point::new(0.7, 0.1),
            Point::new(0.2, 0.4),
        ];
        for a in &pts {
            for b in &pts {
                for c in &pts {
                    for d in &pts {
                        assert_eq!(dsign(a, b, c, d), predicates::dot_sign(a, b, c, d));
                        assert_eq!(csign(a, b, c, d), predicates::cross_sign(a, b, c, d));
                    }
                }
            }
        }
    }

    #[test]
    fn gallop_finds_boundary_from_any_guess() {
        for n in 2..40usize {
            for boundary in 0..n - 1 {
                for g in 0..n + 2 {
                    let pred = |j: usize| if j <= boundary { 1 } else { -1 };
                    let (j, _) = gallop(0, 1, n - 1, Some(g), pred);
                    assert_eq!(j, boundary, "n {n} b {boundary} g {g}");
                }
            }
        }
    }

    #[test]
    fn notch_outline_follows_reflex_vertex() {
        let p = poly(&[[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 1.0], [0.0, 4.0]]);
        let s = edge_shadow(&p, 0);
        let want = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 1.0], [0.0, 4.0]];
        let got: Vec<[f64; 2]> = s.vertices.iter().map(|q| [q.x, q.y]).collect();
        assert_eq!(got, want);
        // edge 1 (the right side, normals pointing -x): the normal at (4, 4) leaves at once
        // (angle 45 degrees); the normal at (4, 0) runs along the bottom edge (right angle)
        let s1 = edge_shadow(&p, 1);
        assert_eq!(s1.exit_right.at_vertex, Some(2));
        assert_eq!(s1.exit_left.at_vertex, Some(1));
    }
}
