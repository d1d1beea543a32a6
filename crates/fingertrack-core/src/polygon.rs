//! `Polygon`: validated, canonical counter-clockwise, f64 (SPEC 2).

use crate::error::{Error, Result};
use crate::geometry::{Point, Vector};
use crate::predicates::{cross_sign, dot_sign, lex_cmp, orient, segments_intersect};

/// Options of [`Polygon::with_options`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PolygonOptions {
    /// Merge vertices with a straight (180-degree) angle instead of rejecting them.
    pub merge_collinear: bool,
}

/// A simple polygon, validated and stored counter-clockwise (SPEC 1-2).
///
/// Edge `i` joins `v_i` and `v_{i+1 mod n}`; its inward normal is `perp(t_i)`.
///
/// # Examples
/// ```
/// use fingertrack_core::Polygon;
/// // clockwise input is reversed, keeping the first vertex
/// let p = Polygon::new(&[[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]]).unwrap();
/// assert!(p.input_reversed());
/// assert_eq!(p.vertices_array()[1], [1.0, 0.0]);
/// assert_eq!(p.input_index(0), 2);
/// assert!(p.is_convex());
/// assert_eq!(p.area(), 0.5);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    vertices: Vec<Point>,
    input_reversed: bool,
    /// canonical edge -> first input edge it covers
    input_edge: InputEdges,
    convex: bool,
    well_scaled: bool,
    /// `(fl(max x - min x), fl(max y - min y))` over the vertices
    extents: (f64, f64),
}

/// Nonzero coordinate magnitudes inside which the f64 fast filters of the core cannot
/// overflow or underflow (2^-300 .. 2^300); outside it decisions take the exact paths.
pub const WELL_SCALED_RANGE: (f64, f64) = (4.909093465297727e-91, 2.037035976334486e90);

impl Polygon {
    /// Validates `coords` (SPEC 2) with default options.
    ///
    /// # Errors
    /// [`Error::TooFewVertices`], [`Error::NonFiniteCoordinate`], [`Error::DuplicateVertex`],
    /// [`Error::CollinearVertices`], [`Error::SelfIntersection`], [`Error::ZeroArea`].
    pub fn new(coords: &[[f64; 2]]) -> Result<Self> {
        Self::with_options(coords, PolygonOptions::default())
    }

    /// Validates `coords` (SPEC 2).
    ///
    /// # Errors
    /// As [`Polygon::new`].
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, PolygonOptions, Error};
    /// let sq = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
    /// assert!(matches!(Polygon::new(&sq), Err(Error::CollinearVertices { index: 1, .. })));
    /// let p = Polygon::with_options(&sq, PolygonOptions { merge_collinear: true }).unwrap();
    /// assert_eq!(p.n(), 4);
    /// ```
    pub fn with_options(coords: &[[f64; 2]], opts: PolygonOptions) -> Result<Self> {
        let mut n = coords.len();
        if n >= 2 && coords[0] == coords[n - 1] {
            n -= 1; // closing vertex (never equal when NaN)
        }
        // one pass: the points, finiteness, scale, and the convex verdict
        let scan = scan(&coords[..n]);
        if !scan.finite {
            let (index, c) = coords
                .iter()
                .enumerate()
                .find(|(_, c)| !(c[0].is_finite() && c[1].is_finite()))
                .unwrap_or((0, &[f64::NAN, f64::NAN]));
            return Err(Error::NonFiniteCoordinate {
                index,
                x: c[0],
                y: c[1],
            });
        }
        let pts = scan.points;
        if let Some(ccw) = scan.convex_ccw {
            // one pass of exact orientation tests proved a strictly convex, simple polygon
            // (so its vertices are distinct and no angle is straight)
            let (vertices, input_edge) = if ccw {
                (pts, InputEdges::Identity)
            } else {
                let v: Vec<Point> = (0..n).map(|i| pts[(n - i) % n]).collect();
                (v, InputEdges::Reversed)
            };
            return Ok(Polygon {
                vertices,
                input_reversed: !ccw,
                input_edge,
                convex: true,
                well_scaled: scan.well_scaled,
                extents: scan.extents,
            });
        }
        Self::validate_general(pts, opts)
    }

    /// The general validation (any input, including every non-convex or degenerate one):
    /// duplicates by sorting, straight angles, convexity, and a sweep for simplicity.
    fn validate_general(pts: Vec<Point>, opts: PolygonOptions) -> Result<Self> {
        let n = pts.len();
        check_duplicates(&pts)?;
        if n < 3 {
            return Err(Error::TooFewVertices { got: n });
        }
        let kept = straight_angles(&pts, opts.merge_collinear)?;
        if kept.len() < 3 {
            return Err(Error::ZeroArea { n });
        }
        let m = kept.len();
        let at = |a: usize| &pts[kept[a % m]];
        let turns: Vec<i8> = (0..m)
            .map(|a| orient(at(a + m - 1), at(a), at(a + 1)))
            .collect();
        let all_left = turns.iter().all(|&o| o > 0);
        let all_right = turns.iter().all(|&o| o < 0);
        let mut convex = false;
        let ccw = if (all_left || all_right) && winding_of_directions(&pts, &kept).abs() == 1 {
            convex = true;
            all_left
        } else {
            check_simple(&pts, &kept)?;
            // orientation at the lexicographically smallest vertex decides for a simple polygon
            let low = (0..m)
                .min_by(|&a, &b| lex_cmp(at(a), at(b)).cmp(&0))
                .unwrap_or(0);
            turns[low] > 0
        };
        let (vertices, input_edge) = if ccw {
            let v: Vec<Point> = kept.iter().map(|&k| pts[k]).collect();
            (v, kept)
        } else {
            // v_i = w_{k_{(m-i) mod m}}; edge i runs from kept[(m-i)%m] back to kept[m-i-1]
            let v: Vec<Point> = (0..m).map(|i| pts[kept[(m - i) % m]]).collect();
            let e: Vec<usize> = (0..m)
                .map(|i| {
                    let from = kept[(m - i) % m];
                    (from + n - 1) % n
                })
                .collect();
            (v, e)
        };
        Ok(Self::finish(
            vertices,
            !ccw,
            InputEdges::Explicit(input_edge),
            convex,
        ))
    }

    fn finish(
        vertices: Vec<Point>,
        input_reversed: bool,
        input_edge: InputEdges,
        convex: bool,
    ) -> Self {
        let (lo, hi) = WELL_SCALED_RANGE;
        let ok = |x: f64| x == 0.0 || (lo..=hi).contains(&x.abs());
        let mut well_scaled = true;
        let mut b = Bounds::new();
        for v in &vertices {
            well_scaled &= ok(v.x) & ok(v.y);
            b.add(v);
        }
        Polygon {
            vertices,
            input_reversed,
            input_edge,
            convex,
            well_scaled,
            extents: b.extents(),
        }
    }

    /// Number of vertices (and edges).
    #[inline]
    pub fn n(&self) -> usize {
        self.vertices.len()
    }

    /// The canonical counter-clockwise vertices.
    #[inline]
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// The canonical vertices as `[x, y]` rows.
    pub fn vertices_array(&self) -> Vec<[f64; 2]> {
        self.vertices.iter().map(|p| [p.x, p.y]).collect()
    }

    /// Vertex `i mod n`.
    #[inline]
    pub fn vertex(&self, i: usize) -> &Point {
        let n = self.vertices.len();
        // no division in the common cases i < 2n
        let k = if i < n {
            i
        } else if i < 2 * n {
            i - n
        } else {
            i % n
        };
        &self.vertices[k]
    }

    /// The endpoints `(v_i, v_{i+1})` of edge `i mod n`.
    #[inline]
    pub fn edge(&self, i: usize) -> (&Point, &Point) {
        (self.vertex(i), self.vertex(i + 1))
    }

    /// `v_{i+1} - v_i` in f64 (rounded; exact decisions use the endpoints).
    #[inline]
    pub fn edge_vector(&self, i: usize) -> Vector {
        let (a, b) = self.edge(i);
        b - a
    }

    /// Length of edge `i`.
    #[inline]
    pub fn edge_length(&self, i: usize) -> f64 {
        let (a, b) = self.edge(i);
        (b.x - a.x).hypot(b.y - a.y)
    }

    /// Unit inward normal of edge `i`: `perp(t_i)`.
    #[inline]
    pub fn inward_normal(&self, i: usize) -> Vector {
        let d = self.edge_vector(i);
        Vector::new(-d.y, d.x) / d.norm()
    }

    /// Is the polygon convex? Exact (every turn tested with `orient2d`).
    #[inline]
    pub fn is_convex(&self) -> bool {
        self.convex
    }

    /// Are all nonzero coordinates within [`WELL_SCALED_RANGE`]? Fast f64 filters may be
    /// used only then (they assume no overflow or underflow); otherwise exact paths decide.
    #[inline]
    pub fn is_well_scaled(&self) -> bool {
        self.well_scaled
    }

    /// The rounded extents `(fl(max x - min x), fl(max y - min y))` of the vertices, found by
    /// the validation pass. Every rounded coordinate difference of two vertices is at most
    /// the extent in magnitude (rounding is monotone), which the certified filters of the
    /// pairing use as one magnitude bound for a whole polygon.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::Polygon;
    /// let t = Polygon::new(&[[-1.0, 0.5], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// assert_eq!(t.extents(), (7.0, 5.0));
    /// ```
    #[inline]
    pub fn extents(&self) -> (f64, f64) {
        self.extents
    }

    /// Was the input clockwise (and so reversed)?
    #[inline]
    pub fn input_reversed(&self) -> bool {
        self.input_reversed
    }

    /// The caller's edge index of canonical edge `i` (the first input edge it covers when
    /// collinear vertices were merged).
    #[inline]
    pub fn input_index(&self, i: usize) -> usize {
        let n = self.n();
        match &self.input_edge {
            InputEdges::Identity => i % n,
            InputEdges::Reversed => n - 1 - i % n,
            InputEdges::Explicit(e) => e[i % e.len()],
        }
    }

    /// Area (shoelace, f64, positive).
    ///
    /// Scale-safe: each axis is scaled by a power of two (exact) so that no product can
    /// overflow, every term `x_i y_{i+1} - x_{i+1} y_i` is formed exactly (fused
    /// multiply-add) and the terms are summed with compensation (Neumaier), so the result is
    /// accurate even far from the origin or with coordinates near `f64::MAX`; it is `inf` only
    /// when the true area exceeds `f64::MAX`.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::Polygon;
    /// let p = Polygon::new(&[[3.0, 5.99231045e307], [0.0, 0.0], [0.0, 1.0]]).unwrap();
    /// assert_eq!(p.area(), 1.5);
    /// let far = Polygon::new(&[[1e8, 1e8], [1e8 + 1.0, 1e8], [1e8 + 1.0, 1e8 + 1.0], [1e8, 1e8 + 1.0]]).unwrap();
    /// assert_eq!(far.area(), 1.0);
    /// ```
    pub fn area(&self) -> f64 {
        let (mut mx, mut my) = (0.0f64, 0.0f64);
        for v in &self.vertices {
            mx = mx.max(v.x.abs());
            my = my.max(v.y.abs());
        }
        let (kx, ky) = (pow2_exponent(mx), pow2_exponent(my));
        let scaled = |v: &Point| (mul_pow2(v.x, -kx), mul_pow2(v.y, -ky));
        let mut sum = Neumaier::default();
        let n = self.n();
        let mut prev = scaled(&self.vertices[n - 1]);
        for v in &self.vertices {
            let cur = scaled(v);
            // prev.x * cur.y - cur.x * prev.y, each product split exactly into two floats
            let p = prev.0 * cur.1;
            let pe = prev.0.mul_add(cur.1, -p);
            let q = cur.0 * prev.1;
            let qe = cur.0.mul_add(prev.1, -q);
            sum.add(p);
            sum.add(-q);
            sum.add(pe);
            sum.add(-qe);
            prev = cur;
        }
        let area = mul_pow2(0.5 * sum.value(), kx + ky);
        if area > 0.0 {
            return area;
        }
        // the polygon is CCW, so the exact area is positive: a value <= 0 comes from error
        // terms that fell into the subnormal range; evaluate the shoelace exactly instead
        exact_area(&self.vertices)
    }

    /// Diameter: the largest distance between two vertices (rotating calipers on the
    /// convex hull, O(n log n)).
    ///
    /// Scale-safe: the hull is translated to its bounding box corner and scaled by a power of
    /// two to unit size before the calipers (no overflow near `f64::MAX`, no underflow near
    /// `1e-160`); the largest squared distance there is rooted and scaled back.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::Polygon;
    /// let p = Polygon::new(&[[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]).unwrap();
    /// assert_eq!(p.diameter(), 5.0);
    /// let big = Polygon::new(&[[1e200, 1e200], [1.5e200, 1e200], [1e200, 1.5e200]]).unwrap();
    /// assert!((big.diameter() / 0.5e200f64.hypot(0.5e200) - 1.0).abs() < 1e-15);
    /// ```
    pub fn diameter(&self) -> f64 {
        let hull = if self.convex {
            self.vertices.clone()
        } else {
            convex_hull(&self.vertices)
        };
        let h = hull.len();
        if h < 2 {
            return 0.0;
        }
        let (mut x0, mut y0, mut x1, mut y1) =
            (f64::INFINITY, f64::INFINITY, -f64::INFINITY, -f64::INFINITY);
        for q in &hull {
            x0 = x0.min(q.x);
            y0 = y0.min(q.y);
            x1 = x1.max(q.x);
            y1 = y1.max(q.y);
        }
        // spans beyond f64::MAX: halve first (exact for such huge coordinates)
        let pre = if (x1 - x0).is_finite() && (y1 - y0).is_finite() {
            0
        } else {
            -1
        };
        let span =
            (mul_pow2(x1, pre) - mul_pow2(x0, pre)).max(mul_pow2(y1, pre) - mul_pow2(y0, pre));
        let k = pow2_exponent(span);
        let unit: Vec<Point> = hull
            .iter()
            .map(|q| {
                Point::new(
                    mul_pow2(mul_pow2(q.x, pre) - mul_pow2(x0, pre), -k),
                    mul_pow2(mul_pow2(q.y, pre) - mul_pow2(y0, pre), -k),
                )
            })
            .collect();
        let mut best = 0.0f64;
        let mut j = 1;
        // squared distances are safe in the unit-sized frame (at most 8, no overflow)
        let dist2 = |a: &Point, b: &Point| (b.x - a.x).powi(2) + (b.y - a.y).powi(2);
        for i in 0..h {
            let (a, b) = (&hull[i], &hull[(i + 1) % h]);
            // rotating calipers: advance j while hull[j + 1] is farther from line ab than
            // hull[j], i.e. det(b - a, hull[j + 1] - hull[j]) > 0, decided exactly on the
            // input coordinates (an f64 area comparison stops early on tiny hull edges)
            let mut steps = 0;
            let mut turn = cross_sign(a, b, &hull[j % h], &hull[(j + 1) % h]);
            while steps < h && turn > 0 {
                j += 1;
                steps += 1;
                turn = cross_sign(a, b, &hull[j % h], &hull[(j + 1) % h]);
            }
            let (ua, ub, uj) = (&unit[i], &unit[(i + 1) % h], &unit[j % h]);
            best = best.max(dist2(uj, ua)).max(dist2(uj, ub));
            if turn == 0 {
                // an edge parallel to ab: its far end is antipodal to a and b too
                let uk = &unit[(j + 1) % h];
                best = best.max(dist2(uk, ua)).max(dist2(uk, ub));
            }
        }
        mul_pow2(best.sqrt(), k - pre)
    }
}

/// How canonical edges map to the caller's edges.
#[derive(Debug, Clone, PartialEq)]
enum InputEdges {
    /// Canonical edge `i` is input edge `i`.
    Identity,
    /// Clockwise input without merged vertices: canonical edge `i` is input edge `n - 1 - i`.
    Reversed,
    /// Any other case: the table.
    Explicit(Vec<usize>),
}

/// What one pass over the input coordinates finds ([`scan`]).
struct Scan {
    points: Vec<Point>,
    finite: bool,
    well_scaled: bool,
    /// `Some(ccw)`: strictly convex and simple, see [`scan`].
    convex_ccw: Option<bool>,
    /// As [`Polygon::extents`] (meaningful when finite).
    extents: (f64, f64),
}

/// One pass over the input: the points, whether every coordinate is finite and well scaled
/// ([`WELL_SCALED_RANGE`]), and `Some(ccw)` when every turn is strictly left (or every turn
/// strictly right) and the edge directions turn exactly once around, decided exactly; such a
/// closed polygon is strictly convex and simple (its edge directions are strictly monotone
/// over one revolution), so its vertices are distinct and no angle is straight. `None`
/// otherwise, and for fewer than 3 points (the general validation then decides); the verdict
/// is meaningless when some coordinate is not finite.
///
/// The turning is counted as the crossings of direction angle 0, with half 0 = `[0, pi)`
/// and half 1 = `[pi, 2 pi)` from the exact signs of coordinate differences: each turn of a
/// one-signed polygon is below `pi`, so the direction crosses angle 0 exactly when it passes
/// from half 1 to half 0 (left turns) or from half 0 to half 1 (right turns).
fn scan(coords: &[[f64; 2]]) -> Scan {
    let n = coords.len();
    let (lo, hi) = WELL_SCALED_RANGE;
    let scaled = |x: f64| x == 0.0 || (lo..=hi).contains(&x.abs());
    let mut points = Vec::with_capacity(n);
    if n < 3 {
        let mut finite = true;
        for c in coords {
            finite &= c[0].is_finite() & c[1].is_finite();
            points.push(Point::new(c[0], c[1]));
        }
        return Scan {
            points,
            finite,
            well_scaled: false,
            convex_ccw: None,
            extents: (f64::NAN, f64::NAN),
        };
    }
    let half = |p: &Point, q: &Point| {
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        !(dy > 0.0 || (dy == 0.0 && dx > 0.0))
    };
    let pt = |c: &[f64; 2]| Point::new(c[0], c[1]);
    let (mut left, mut right, mut up, mut down) = (0usize, 0usize, 0usize, 0usize);
    let (mut finite, mut well_scaled) = (true, true);
    let mut b = Bounds::new();
    let mut prev = pt(&coords[n - 1]);
    let mut cur = pt(&coords[0]);
    let mut h_prev = half(&prev, &cur);
    for k in 0..n {
        let next = pt(&coords[if k + 1 == n { 0 } else { k + 1 }]);
        points.push(cur);
        finite &= cur.x.is_finite() & cur.y.is_finite();
        well_scaled &= scaled(cur.x) & scaled(cur.y);
        b.add(&cur);
        let o = orient(&prev, &cur, &next);
        left += (o > 0) as usize;
        right += (o < 0) as usize;
        let h = half(&cur, &next);
        up += (h_prev & !h) as usize;
        down += (!h_prev & h) as usize;
        h_prev = h;
        prev = cur;
        cur = next;
    }
    let convex_ccw = if !finite {
        None
    } else if left == n && up == 1 {
        Some(true)
    } else if right == n && down == 1 {
        Some(false)
    } else {
        None
    };
    Scan {
        points,
        finite,
        well_scaled,
        convex_ccw,
        extents: b.extents(),
    }
}

/// Running coordinate bounds of a vertex sequence.
struct Bounds {
    x: (f64, f64),
    y: (f64, f64),
}

impl Bounds {
    fn new() -> Self {
        Bounds {
            x: (f64::INFINITY, f64::NEG_INFINITY),
            y: (f64::INFINITY, f64::NEG_INFINITY),
        }
    }

    #[inline(always)]
    fn add(&mut self, p: &Point) {
        self.x.0 = if p.x < self.x.0 { p.x } else { self.x.0 };
        self.x.1 = if p.x > self.x.1 { p.x } else { self.x.1 };
        self.y.0 = if p.y < self.y.0 { p.y } else { self.y.0 };
        self.y.1 = if p.y > self.y.1 { p.y } else { self.y.1 };
    }

    /// `(fl(max x - min x), fl(max y - min y))`; NaN or infinite when a coordinate is.
    fn extents(&self) -> (f64, f64) {
        (self.x.1 - self.x.0, self.y.1 - self.y.0)
    }
}

/// `floor(log2(x))` for a finite `x > 0` (0 for 0 and non-finite `x`), from the bits.
fn pow2_exponent(x: f64) -> i32 {
    if !(x.is_finite() && x > 0.0) {
        return 0;
    }
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32;
    if e == 0 {
        // subnormal: 2^-1074 times the mantissa
        -1074 + (63 - bits.leading_zeros() as i32)
    } else {
        e - 1023
    }
}

/// `x * 2^k`, in steps whose factors are representable (exact unless the result
/// overflows or is subnormal).
fn mul_pow2(mut x: f64, mut k: i32) -> f64 {
    while k != 0 {
        let step = k.clamp(-1000, 1000);
        x *= f64::from_bits(((1023 + step) as u64) << 52);
        k -= step;
    }
    x
}

/// Neumaier's compensated sum.
#[derive(Default)]
struct Neumaier {
    sum: f64,
    comp: f64,
}

impl Neumaier {
    #[inline]
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.comp += (self.sum - t) + x;
        } else {
            self.comp += (x - t) + self.sum;
        }
        self.sum = t;
    }

    fn value(&self) -> f64 {
        self.sum + self.comp
    }
}

/// The shoelace area evaluated exactly in rationals, rounded to f64 once (0 only when the
/// exact area is below half the smallest subnormal).
fn exact_area(vertices: &[Point]) -> f64 {
    use crate::numeric::rational_from_f64;
    use num_traits::ToPrimitive;
    let n = vertices.len();
    let mut sum = crate::numeric::Rational::from_integer(0.into());
    for i in 0..n {
        let (a, b) = (&vertices[i], &vertices[(i + 1) % n]);
        sum += rational_from_f64(a.x) * rational_from_f64(b.y)
            - rational_from_f64(b.x) * rational_from_f64(a.y);
    }
    (sum / crate::numeric::Rational::from_integer(2.into()))
        .to_f64()
        .unwrap_or(0.0)
        .max(0.0)
}

/// Andrew's monotone chain (exact orientation), counter-clockwise, no collinear points.
fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut p: Vec<Point> = points.to_vec();
    p.sort_by(|a, b| lex_cmp(a, b).cmp(&0));
    let mut lower: Vec<Point> = Vec::new();
    for q in &p {
        while lower.len() >= 2 && orient(&lower[lower.len() - 2], &lower[lower.len() - 1], q) <= 0 {
            lower.pop();
        }
        lower.push(*q);
    }
    let mut upper: Vec<Point> = Vec::new();
    for q in p.iter().rev() {
        while upper.len() >= 2 && orient(&upper[upper.len() - 2], &upper[upper.len() - 1], q) <= 0 {
            upper.pop();
        }
        upper.push(*q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

fn check_duplicates(pts: &[Point]) -> Result<()> {
    let mut idx: Vec<usize> = (0..pts.len()).collect();
    idx.sort_by(|&a, &b| lex_cmp(&pts[a], &pts[b]).cmp(&0).then(a.cmp(&b)));
    let mut found: Option<(usize, usize)> = None;
    for w in idx.windows(2) {
        if pts[w[0]] == pts[w[1]] {
            let pair = (w[0].min(w[1]), w[0].max(w[1]));
            found = Some(match found {
                Some(f) if f <= pair => f,
                _ => pair,
            });
        }
    }
    match found {
        Some((first, second)) => Err(Error::DuplicateVertex {
            first,
            second,
            x: pts[first].x,
            y: pts[first].y,
        }),
        None => Ok(()),
    }
}

/// Returns the input indices of the vertices kept after removing (merge) or rejecting
/// straight angles; spikes (a 0-degree turn back along the edge) are self-touching.
fn straight_angles(pts: &[Point], merge: bool) -> Result<Vec<usize>> {
    let n = pts.len();
    if (0..n).all(|k| orient(&pts[(k + n - 1) % n], &pts[k], &pts[(k + 1) % n]) == 0) {
        return Err(Error::ZeroArea { n });
    }
    // doubly linked list over the input indices
    let mut prev: Vec<usize> = (0..n).map(|k| (k + n - 1) % n).collect();
    let mut next: Vec<usize> = (0..n).map(|k| (k + 1) % n).collect();
    let mut alive = vec![true; n];
    let mut count = n;
    let mut stack: Vec<usize> = (0..n).rev().collect();
    while let Some(k) = stack.pop() {
        if !alive[k] || count < 3 {
            continue;
        }
        let (a, b) = (prev[k], next[k]);
        if orient(&pts[a], &pts[k], &pts[b]) != 0 {
            continue;
        }
        if dot_sign(&pts[a], &pts[k], &pts[k], &pts[b]) < 0 {
            // a spike: edges (a,k) and (k,b) fold onto each other
            return Err(Error::SelfIntersection {
                edge_a: a,
                edge_b: k,
            });
        }
        if !merge {
            return Err(Error::CollinearVertices {
                index: k,
                prev: a,
                next: b,
                x: pts[k].x,
                y: pts[k].y,
            });
        }
        alive[k] = false;
        count -= 1;
        next[a] = b;
        prev[b] = a;
        stack.push(a);
        stack.push(b);
    }
    Ok((0..n).filter(|&k| alive[k]).collect())
}

/// Number of times the edge directions turn around (exact, for polygons whose turns all
/// have one sign): counts the crossings of direction angle 0.
fn winding_of_directions(pts: &[Point], kept: &[usize]) -> i64 {
    let m = kept.len();
    // half 0: angle in [0, pi), half 1: [pi, 2 pi); signs of float differences are exact
    let half = |a: usize| {
        let p = &pts[kept[a % m]];
        let q = &pts[kept[(a + 1) % m]];
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        if dy > 0.0 || (dy == 0.0 && dx > 0.0) {
            0
        } else {
            1
        }
    };
    let mut up = 0i64;
    let mut down = 0i64;
    for a in 0..m {
        let (h0, h1) = (half(a), half(a + 1));
        if h0 == 1 && h1 == 0 {
            up += 1;
        } else if h0 == 0 && h1 == 1 {
            down += 1;
        }
    }
    // all-left polygons cross angle 0 upward once per turn; all-right ones downward
    let left = orient(&pts[kept[m - 1]], &pts[kept[0]], &pts[kept[1 % m]]) > 0;
    if left {
        up
    } else {
        -down
    }
}

/// Exact simplicity test: every pair of non-adjacent edges is disjoint. A sweep over the
/// edges sorted by their lowest x, testing only edges whose x-ranges overlap.
fn check_simple(pts: &[Point], kept: &[usize]) -> Result<()> {
    let m = kept.len();
    let seg = |e: usize| (&pts[kept[e]], &pts[kept[(e + 1) % m]]);
    let xmin = |e: usize| {
        let (a, b) = seg(e);
        a.x.min(b.x)
    };
    let xmax = |e: usize| {
        let (a, b) = seg(e);
        a.x.max(b.x)
    };
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| xmin(a).total_cmp(&xmin(b)));
    let mut active: Vec<usize> = Vec::new();
    let mut worst: Option<(usize, usize)> = None;
    for &e in &order {
        let x0 = xmin(e);
        active.retain(|&f| xmax(f) >= x0);
        for &f in &active {
            let adjacent = (e + 1) % m == f || (f + 1) % m == e;
            if adjacent && m > 3 {
                continue;
            }
            if m == 3 {
                continue; // a triangle with no straight angle is simple
            }
            let (a, b) = seg(e);
            let (c, d) = seg(f);
            if segments_intersect(a, b, c, d) {
                let pair = (kept[e.min(f)], kept[e.max(f)]);
                worst = Some(match worst {
                    Some(w) if w <= pair => w,
                    _ => pair,
                });
            }
        }
        active.push(e);
    }
    match worst {
        Some((edge_a, edge_b)) => Err(Error::SelfIntersection { edge_a, edge_b }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extents_are_those_of_the_canonical_vertices() {
        let fold = |v: &[Point]| {
            let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for p in v {
                (x0, x1, y0, y1) = (x0.min(p.x), x1.max(p.x), y0.min(p.y), y1.max(p.y));
            }
            (x1 - x0, y1 - y0)
        };
        let rings: [&[[f64; 2]]; 5] = [
            &[[0.1, 0.2], [3.3, -0.7], [2.0, 5.5]], // convex ccw
            &[[2.0, 5.5], [3.3, -0.7], [0.1, 0.2]], // convex cw
            &[[0.0, 0.0], [2.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]], // straight angle
            &[
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 1.0],
                [1.0, 1.0],
                [1.0, 2.0],
                [0.0, 2.0],
            ], // L
            &[[-1e-3, 7.0], [1e3, 7.5], [0.25, 9.0], [-1e-3, 7.0]], // closing vertex
        ];
        for (k, r) in rings.iter().enumerate() {
            let opts = PolygonOptions {
                merge_collinear: true,
            };
            let p = Polygon::with_options(r, opts).unwrap();
            assert_eq!(p.extents(), fold(p.vertices()), "ring {k}");
        }
    }

    #[test]
    fn errors_name_the_bad_value() {
        assert_eq!(
            Polygon::new(&[[0.0, 0.0], [1.0, 0.0]]),
            Err(Error::TooFewVertices { got: 2 })
        );
        assert!(matches!(
            Polygon::new(&[[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]]),
            Err(Error::NonFiniteCoordinate { index: 1, .. })
        ));
        assert!(matches!(
            Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 0.0]]),
            Err(Error::DuplicateVertex {
                first: 1,
                second: 3,
                ..
            })
        ));
        assert_eq!(
            Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
            Err(Error::ZeroArea { n: 3 })
        );
        // bow-tie
        assert!(matches!(
            Polygon::new(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]),
            Err(Error::SelfIntersection { .. })
        ));
    }

    #[test]
    fn closing_vertex_is_dropped() {
        let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]).unwrap();
        assert_eq!(p.n(), 3);
        assert!(!p.input_reversed());
    }

    #[test]
    fn clockwise_mapping() {
        let w = [[0.0, 0.0], [0.0, 2.0], [2.0, 2.0], [2.0, 0.0]];
        let p = Polygon::new(&w).unwrap();
        assert!(p.input_reversed());
        assert_eq!(
            p.vertices_array(),
            vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]
        );
        for i in 0..4 {
            assert_eq!(p.input_index(i), (4 - 1 - i) % 4);
        }
    }

    #[test]
    fn nonconvex_simple_polygon() {
        let p =
            Polygon::new(&[[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 1.0], [0.0, 4.0]]).unwrap();
        assert!(!p.is_convex());
        assert!(!p.input_reversed());
    }

    #[test]
    fn double_wound_star_is_rejected() {
        // a pentagram: all turns left but the directions wind twice
        let pts: Vec<[f64; 2]> = (0..5)
            .map(|k| {
                let a = (k as f64) * 4.0 * std::f64::consts::PI / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        assert!(matches!(
            Polygon::new(&pts),
            Err(Error::SelfIntersection { .. })
        ));
    }

    #[test]
    fn merged_first_vertex_maps_to_covering_edge() {
        let sq = [[1.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [0.0, 0.0]];
        let p = Polygon::with_options(
            &sq,
            PolygonOptions {
                merge_collinear: true,
            },
        )
        .unwrap();
        assert_eq!(p.n(), 4);
        assert_eq!(p.vertices()[0], Point::new(2.0, 0.0));
        assert_eq!(p.input_index(3), 4);
    }

    /// The general validation on the same input (closing vertex dropped).
    fn general(v: &[[f64; 2]]) -> Result<Polygon> {
        let mut n = v.len();
        if n >= 2 && v[0] == v[n - 1] {
            n -= 1;
        }
        let pts = v[..n].iter().map(|c| Point::new(c[0], c[1])).collect();
        Polygon::validate_general(pts, PolygonOptions::default())
    }

    fn assert_same(v: &[[f64; 2]]) {
        let fast = Polygon::new(v);
        let slow = general(v);
        match (&fast, &slow) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.vertices, b.vertices, "{v:?}");
                assert_eq!(
                    (a.input_reversed, a.convex, a.well_scaled),
                    (b.input_reversed, b.convex, b.well_scaled),
                    "{v:?}"
                );
                for i in 0..a.n() + 2 {
                    assert_eq!(a.input_index(i), b.input_index(i), "{v:?}");
                }
            }
            _ => assert_eq!(fast, slow, "{v:?}"),
        }
    }

    /// The one-pass convex validation gives exactly the general validation's polygon (or
    /// error) on random convex polygons in both orientations, small lattice polygons (many
    /// collinear, repeated, self-touching and non-convex cases), and at scales 2^-1074 to
    /// 2^1000 (subnormal, tiny, huge).
    #[test]
    fn fast_convex_validation_equals_the_general_one() {
        let mut r = crate::random::SplitMix64::new(99);
        let scales = [
            1.0,
            0.1,
            f64::from_bits(1), // 2^-1074: subnormal lattice
            2f64.powi(-500),
            2f64.powi(500),
            2f64.powi(1000),
            3.0e-310,
        ];
        let mut convex = 0;
        for k in 0..6000 {
            let s = scales[k % scales.len()];
            let m = 3 + r.below(6) as usize;
            let mut v: Vec<[f64; 2]> = (0..m)
                .map(|_| [(r.below(5) as f64 - 2.0) * s, (r.below(5) as f64 - 2.0) * s])
                .collect();
            if k % 3 == 0 {
                v.push(v[0]);
            }
            assert_same(&v);
            v.reverse();
            assert_same(&v);
            convex += Polygon::new(&v).map_or(0, |p| p.is_convex() as usize);
        }
        assert!(convex > 500, "{convex}");
        for n in [3usize, 4, 10, 100, 1000] {
            for seed in 0..5 {
                let v = crate::random::random_convex_polygon(n, seed).unwrap();
                for s in [1.0, 2f64.powi(-500), 2f64.powi(500), 1e-310] {
                    let mut w: Vec<[f64; 2]> = v.iter().map(|c| [c[0] * s, c[1] * s]).collect();
                    assert_same(&w);
                    assert!(Polygon::new(&w).unwrap().is_convex());
                    w.reverse();
                    assert_same(&w);
                }
            }
        }
        // a doubly wound star and a convex polygon run twice are not "turning once"
        let star: Vec<[f64; 2]> = (0..7)
            .map(|k| {
                let a = (k as f64) * 4.0 * std::f64::consts::PI / 7.0;
                [a.cos(), a.sin()]
            })
            .collect();
        assert_same(&star);
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let twice: Vec<[f64; 2]> = sq.iter().chain(sq.iter()).copied().collect();
        assert_same(&twice);
        assert!(Polygon::new(&twice).is_err());
    }

    /// The exact area (rational shoelace) rounded once, for the scale tests.
    fn exact_area(p: &Polygon) -> f64 {
        use crate::numeric::rational_from_f64 as q;
        use num_traits::ToPrimitive;
        let v = p.vertices();
        let n = v.len();
        let mut s = crate::numeric::Rational::from_integer(0.into());
        for i in 0..n {
            let (a, b) = (&v[i], &v[(i + 1) % n]);
            s += q(a.x) * q(b.y) - q(b.x) * q(a.y);
        }
        (s / crate::numeric::Rational::from_integer(2.into()))
            .to_f64()
            .unwrap_or(f64::NAN)
    }

    /// Area: within a few ulps of the exact rational shoelace from 2^-500 to 2^480 and
    /// near f64::MAX (the junk suite's NaN at 6e307), far from the origin, long and thin.
    #[test]
    fn area_is_accurate_at_every_scale() {
        let thin = Polygon::new(&[[3.0, 5.99231045e307], [0.0, 0.0], [0.0, 1.0]]).unwrap();
        assert_eq!(thin.area(), 1.5);
        let mut r = crate::random::SplitMix64::new(3);
        for k in 0..400 {
            let v = crate::random::random_convex_polygon(3 + (k % 40), k as u64).unwrap();
            let e = [-500, -480, -300, 0, 300, 450, 480][k % 7];
            let (ox, oy) = ((r.below(1000) as f64) * 1e6, -(r.below(1000) as f64));
            let w: Vec<[f64; 2]> = v
                .iter()
                .map(|c| [mul_pow2(c[0] + ox, e), mul_pow2(c[1] + oy, e)])
                .collect();
            let Ok(p) = Polygon::new(&w) else { continue };
            let (got, want) = (p.area(), exact_area(&p));
            assert!(
                got > 0.0 && (got - want).abs() <= 4.0 * f64::EPSILON * want,
                "{got} {want} 2^{e}"
            );
        }
        // a true area above f64::MAX is inf, not NaN
        let huge =
            Polygon::new(&[[-1.5e308, -1.5e308], [1.5e308, -1.5e308], [0.0, 1.5e308]]).unwrap();
        assert_eq!(huge.area(), f64::INFINITY);
    }

    /// Diameter: equal (to 1e-15 relative) to the brute-force largest `hypot` over all
    /// vertex pairs, at 1e-160, 1e200 and around 1e300 (the junk suite's overflow at 1e200).
    #[test]
    fn diameter_is_accurate_at_every_scale() {
        let p = Polygon::new(&[[1e200, 1e200], [1.5e200, 1e200], [1e200, 1.5e200]]).unwrap();
        let want = 0.5e200f64.hypot(0.5e200);
        assert!((p.diameter() / want - 1.0).abs() <= 1e-15);
        for (k, scale) in [1e-160, 1e-300, 1e200, 1e300, 1.0, 3e-320]
            .into_iter()
            .enumerate()
        {
            for seed in 0..20 {
                let v =
                    crate::random::random_convex_polygon(5 + seed as usize, seed + 10 * k as u64)
                        .unwrap();
                let mut w: Vec<[f64; 2]> = v.iter().map(|c| [c[0] * scale, c[1] * scale]).collect();
                if seed % 2 == 1 {
                    // a non-convex outline: push one vertex inwards
                    let m = w.len();
                    let c = [(w[0][0] + w[m / 2][0]) / 2.0, (w[0][1] + w[m / 2][1]) / 2.0];
                    w[1] = [(w[1][0] + c[0]) / 2.0, (w[1][1] + c[1]) / 2.0];
                }
                let Ok(p) = Polygon::new(&w) else { continue };
                let vs = p.vertices();
                let mut brute = 0.0f64;
                for a in vs {
                    for b in vs {
                        brute = brute.max((b.x - a.x).hypot(b.y - a.y));
                    }
                }
                let got = p.diameter();
                let tol = if scale < 1e-300 { 1e-5 } else { 1e-15 };
                assert!((got / brute - 1.0).abs() <= tol, "{got} {brute} at {scale}");
            }
        }
        // a span beyond f64::MAX: the true diameter overflows
        let wide = Polygon::new(&[[-1.5e308, 0.0], [1.5e308, 0.0], [0.0, 1.0]]).unwrap();
        assert_eq!(wide.diameter(), f64::INFINITY);
        let wide = Polygon::new(&[[-0.8e308, 0.0], [0.8e308, 0.0], [0.0, 1.0]]).unwrap();
        assert_eq!(wide.diameter(), 1.6e308);
    }
}
