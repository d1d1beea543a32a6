//! Seeded test polygons, exact on an integer lattice (SPEC 9 `random_convex_polygon`, and the
//! two adversarial families of SPEC 4-5).
//!
//! Every polygon here is built from integer edge vectors with strictly increasing directions
//! that sum to zero, placed end to end. Such a polygon is strictly convex with exactly one
//! vertex per vector, and since all coordinates are integers below 2^52 they are exact f64:
//! every turn is strictly left under exact `orient2d`, so [`crate::Polygon::new`] accepts it
//! as convex. Each generator checks this with exact integer arithmetic (i128 cross products)
//! before it returns.
//!
//! The random generator is [`SplitMix64`], written out below, and only integer arithmetic
//! decides anything, so a seed gives the same polygon on every platform. The families use no
//! library transcendental function either (their one sine/cosine is a fixed Taylor
//! polynomial in basic IEEE operations), so they too are the same everywhere.
//!
//! # Examples
//! ```
//! use fingertrack_core::{random::random_convex_polygon, Polygon};
//! let v = random_convex_polygon(1000, 7).unwrap();
//! let p = Polygon::new(&v).unwrap();
//! assert_eq!(p.n(), 1000);
//! assert!(p.is_convex());
//! assert_eq!(v, random_convex_polygon(1000, 7).unwrap()); // same seed, same polygon
//! ```

use crate::error::{Error, Result};

/// Largest vertex count the generators accept (2^24 = 16,777,216).
///
/// Above it the coordinates would no longer fit comfortably below 2^52 (the arc family) or
/// random lattice directions would collide too often (Valtr's algorithm on a 2^50 lattice).
pub const MAX_VERTICES: usize = 1 << 24;

/// Largest absolute coordinate any generator returns (2^52): integers up to it are exact f64.
pub const MAX_COORDINATE: i64 = 1 << 52;

/// The SplitMix64 generator (Steele, Lea and Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014; the finaliser of Java's `SplittableRandom`).
///
/// State `s`; each call adds the golden-ratio increment `0x9E3779B97F4A7C15` to `s` and
/// returns the mixed value
/// `z = s; z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9; z = (z ^ (z >> 27)) * 0x94D049BB133111EB;
/// z ^ (z >> 31)` (wrapping u64 arithmetic). Pure integer arithmetic, so the stream of a seed
/// is the same on every platform.
///
/// # Examples
/// ```
/// use fingertrack_core::random::SplitMix64;
/// let mut r = SplitMix64::new(0);
/// assert_eq!(r.next_u64(), 0xE220A8397B1DCDAF); // the reference first output for seed 0
/// assert!(r.below(10) < 10);
/// ```
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator whose state is `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform integer in `[0, m)` (`m > 0`; returns 0 for `m = 0`), unbiased: Lemire's
    /// multiply-and-reject method ("Fast random integer generation in an interval", 2019).
    #[inline]
    pub fn below(&mut self, m: u64) -> u64 {
        if m == 0 {
            return 0;
        }
        let threshold = m.wrapping_neg() % m; // 2^64 mod m
        loop {
            let x = self.next_u64();
            let wide = u128::from(x) * u128::from(m);
            if (wide as u64) >= threshold {
                return (wide >> 64) as u64;
            }
        }
    }

    /// A fair coin.
    #[inline]
    pub fn coin(&mut self) -> bool {
        self.next_u64() >> 63 == 1
    }
}

/// Exact direction order of nonzero integer vectors by angle in `(-pi, pi]`.
fn angle_cmp(a: (i64, i64), b: (i64, i64)) -> std::cmp::Ordering {
    // class 0: angle in (-pi, 0); class 1: [0, pi); class 2: exactly pi
    let class = |v: (i64, i64)| {
        if v.1 < 0 {
            0
        } else if v.1 > 0 || v.0 > 0 {
            1
        } else {
            2
        }
    };
    let (ca, cb) = (class(a), class(b));
    if ca != cb {
        return ca.cmp(&cb);
    }
    // within one class the angles span less than pi: the cross product decides
    let c = cross(a, b);
    0.cmp(&c)
}

#[inline]
fn cross(a: (i64, i64), b: (i64, i64)) -> i128 {
    i128::from(a.0) * i128::from(b.1) - i128::from(a.1) * i128::from(b.0)
}

/// The convex hull of lattice points, counter-clockwise from the lowest-leftmost point, with
/// no collinear vertices (Andrew's monotone chain; exact: i128 cross products). Repeated
/// points are ignored; fewer than 3 distinct points come back as they are (sorted). The
/// parts it makes have many right angles, parallel edges and exits exactly at vertices:
/// the degenerate cases of SPEC 4-6.
///
/// # Examples
/// ```
/// use fingertrack_core::random::lattice_hull;
/// let h = lattice_hull(&[(0, 0), (2, 0), (1, 0), (2, 2), (0, 2), (1, 1), (2, 2)]);
/// assert_eq!(h, [(0, 0), (2, 0), (2, 2), (0, 2)]);
/// ```
pub fn lattice_hull(points: &[(i64, i64)]) -> Vec<(i64, i64)> {
    let mut pts = points.to_vec();
    pts.sort_unstable();
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let turn = |o: (i64, i64), a: (i64, i64), b: (i64, i64)| {
        let w = |p: (i64, i64)| {
            (
                i128::from(p.0) - i128::from(o.0),
                i128::from(p.1) - i128::from(o.1),
            )
        };
        let ((ax, ay), (bx, by)) = (w(a), w(b));
        ax * by - ay * bx
    };
    let mut h: Vec<(i64, i64)> = Vec::with_capacity(pts.len() + 1);
    for pass in 0..2 {
        let start = h.len();
        let mut add = |q: (i64, i64)| {
            while h.len() >= start + 2 && turn(h[h.len() - 2], h[h.len() - 1], q) <= 0 {
                h.pop();
            }
            h.push(q);
        };
        if pass == 0 {
            pts.iter().copied().for_each(&mut add);
        } else {
            pts.iter().rev().copied().for_each(&mut add);
        }
        h.pop();
    }
    h
}

#[inline]
fn dot(a: (i64, i64), b: (i64, i64)) -> i128 {
    i128::from(a.0) * i128::from(b.0) + i128::from(a.1) * i128::from(b.1)
}

/// Places the edge vectors end to end from the origin, checks strict convexity exactly
/// (every consecutive cross product positive, the directions winding once, the sum zero) and
/// the coordinate bound, and translates the polygon so that its minimum x and y are 0.
fn polygon_from_vectors(vs: &[(i64, i64)], what: &str) -> Result<Vec<[f64; 2]>> {
    let n = vs.len();
    let internal =
        |why: &str| Error::InvalidInput(format!("{what}: internal check failed ({why})"));
    let (mut sx, mut sy) = (0i128, 0i128);
    for &v in vs {
        sx += i128::from(v.0);
        sy += i128::from(v.1);
    }
    if sx != 0 || sy != 0 {
        return Err(internal("edge vectors do not close"));
    }
    // strictly left turns everywhere; with a zero sum, a total turn of exactly 2 pi follows
    // from the directions rising through the classes of `angle_cmp` at most once
    let mut descents = 0;
    for k in 0..n {
        let (a, b) = (vs[k], vs[(k + 1) % n]);
        if cross(a, b) <= 0 {
            return Err(internal("a turn is not strictly left"));
        }
        if angle_cmp(a, b) != std::cmp::Ordering::Less {
            descents += 1;
        }
    }
    if descents != 1 {
        return Err(internal("edge directions do not wind exactly once"));
    }
    let mut pts: Vec<(i64, i64)> = Vec::with_capacity(n);
    let (mut x, mut y) = (0i64, 0i64);
    for &v in vs {
        pts.push((x, y));
        x = x
            .checked_add(v.0)
            .ok_or_else(|| internal("coordinate overflow"))?;
        y = y
            .checked_add(v.1)
            .ok_or_else(|| internal("coordinate overflow"))?;
    }
    let minx = pts.iter().map(|p| p.0).min().unwrap_or(0);
    let miny = pts.iter().map(|p| p.1).min().unwrap_or(0);
    let mut out = Vec::with_capacity(n);
    for &(px, py) in &pts {
        let (qx, qy) = (px - minx, py - miny);
        if qx > MAX_COORDINATE || qy > MAX_COORDINATE {
            return Err(internal("coordinates above 2^52"));
        }
        out.push([qx as f64, qy as f64]);
    }
    Ok(out)
}

fn check_n(n: usize, min: usize, what: &str) -> Result<()> {
    if n < min {
        return Err(Error::InvalidInput(format!(
            "{what} needs at least {min} vertices, got {n}"
        )));
    }
    if n > MAX_VERTICES {
        return Err(Error::InvalidInput(format!(
            "{what} supports at most {MAX_VERTICES} vertices, got {n}"
        )));
    }
    Ok(())
}

/// `n` distinct uniform integers in `[0, m)`, sorted (`n <= m`).
fn distinct_sorted(n: usize, m: u64, rng: &mut SplitMix64) -> Vec<i64> {
    let mut v: Vec<i64> = Vec::with_capacity(n);
    while v.len() < n {
        let missing = n - v.len();
        for _ in 0..missing {
            v.push(rng.below(m) as i64);
        }
        v.sort_unstable();
        v.dedup();
    }
    v
}

/// Valtr's split of sorted distinct values into two chains from the minimum to the maximum:
/// the `n` signed differences along them (nonzero, summing to zero).
fn chain_differences(xs: &[i64], rng: &mut SplitMix64) -> Vec<i64> {
    let n = xs.len();
    let (lo, hi) = (xs[0], xs[n - 1]);
    let mut out = Vec::with_capacity(n);
    let (mut last_a, mut last_b) = (lo, lo);
    for &x in &xs[1..n - 1] {
        if rng.coin() {
            out.push(x - last_a);
            last_a = x;
        } else {
            out.push(last_b - x);
            last_b = x;
        }
    }
    out.push(hi - last_a);
    out.push(last_b - hi);
    out
}

/// Lattice size of Valtr's construction for `n` vertices: `clamp(1024 n^2, 2^20, 2^50)`.
fn lattice_size(n: usize) -> u64 {
    let n = n as u128;
    (1024 * n * n).clamp(1 << 20, 1 << 50) as u64
}

/// A random strictly convex polygon with exactly `n` vertices (SPEC 9
/// `random_convex_polygon`): Valtr's algorithm ("Probability that n random points are in
/// convex position", 1995) on an integer lattice.
///
/// With `M = clamp(1024 n^2, 2^20, 2^50)`: draw `n` distinct integers `x` in `[0, M)` and
/// `n` distinct `y`; split the interior values of each at random into two chains from the
/// minimum to the maximum, whose differences give `n` nonzero x-components and `n` nonzero
/// y-components, each summing to zero; pair them in a random order (Fisher-Yates), sort the
/// vectors by angle (exactly) and place them end to end. If two vectors have the same
/// direction (they would merge into one edge) the pairing is redrawn, so the result has
/// exactly `n` vertices. Coordinates are integers in `[0, M)` (exact f64), counter-clockwise,
/// translated so that the smallest x and the smallest y are 0. The stream of [`SplitMix64`]
/// seeded with `seed` decides everything, so the output is the same on every platform.
///
/// # Errors
/// [`Error::InvalidInput`] when `n < 3` or `n > MAX_VERTICES`.
///
/// # Examples
/// ```
/// use fingertrack_core::random::random_convex_polygon;
/// let v = random_convex_polygon(5, 1).unwrap();
/// assert_eq!(v.len(), 5);
/// assert!(v.iter().all(|p| p[0].fract() == 0.0 && p[1].fract() == 0.0));
/// assert!(random_convex_polygon(2, 1).is_err());
/// ```
pub fn random_convex_polygon(n: usize, seed: u64) -> Result<Vec<[f64; 2]>> {
    check_n(n, 3, "random_convex_polygon")?;
    let m = lattice_size(n);
    let mut rng = SplitMix64::new(seed);
    for _redraw in 0..64 {
        let xs = distinct_sorted(n, m, &mut rng);
        let ys = distinct_sorted(n, m, &mut rng);
        let dx = chain_differences(&xs, &mut rng);
        let mut dy = chain_differences(&ys, &mut rng);
        for _shuffle in 0..16 {
            for k in (1..n).rev() {
                let r = rng.below(k as u64 + 1) as usize;
                dy.swap(k, r);
            }
            let mut vs: Vec<(i64, i64)> = dx.iter().copied().zip(dy.iter().copied()).collect();
            vs.sort_unstable_by(|&a, &b| angle_cmp(a, b));
            let merged = (0..n).any(|k| {
                let (a, b) = (vs[k], vs[(k + 1) % n]);
                cross(a, b) == 0 && dot(a, b) > 0
            });
            if !merged {
                return polygon_from_vectors(&vs, "random_convex_polygon");
            }
        }
    }
    Err(Error::InvalidInput(format!(
        "random_convex_polygon: no {n}-gon without parallel edge vectors found for seed {seed}"
    )))
}

/// The "arc over a long edge" family (SPEC 4, FINDINGS Lemma 3.3): one long edge under an
/// arc of `n - 1` short edges, exactly `n` vertices.
///
/// With `L = n - 2`: edge 0 is `((n - 1) L, 0)` from the origin, followed by the arc vectors
/// `(-L, y_k)` with `y_k = (n - 2) - 2k`, `k = 0..n-2` (a parabolic arc from slope -1 to
/// slope 1 whose directions strictly increase since `y` strictly decreases). The long edge has
/// length about `n^2`, the arc edges about `n`; every arc edge is a literal partner of edge 0
/// (its `n - 1` partners are the largest degree of the graph), and the normals of the arc
/// edges exit on edge 0 while its own exits are the arc's ends, which defeats a naive
/// two-pointer sweep of the exits. Coordinates below `n^2`.
///
/// # Errors
/// [`Error::InvalidInput`] when `n < 3` or `n > MAX_VERTICES`.
///
/// # Examples
/// ```
/// use fingertrack_core::{random::arc_over_long_edge, Polygon};
/// let v = arc_over_long_edge(6).unwrap();
/// assert_eq!(v[0..2], [[0.0, 0.0], [20.0, 0.0]]);
/// assert!(Polygon::new(&v).unwrap().is_convex());
/// ```
pub fn arc_over_long_edge(n: usize) -> Result<Vec<[f64; 2]>> {
    check_n(n, 3, "arc_over_long_edge")?;
    let l = (n - 2) as i64;
    let mut vs = Vec::with_capacity(n);
    vs.push(((n as i64 - 1) * l, 0));
    for k in 0..(n - 1) as i64 {
        vs.push((-l, (n as i64 - 2) - 2 * k));
    }
    polygon_from_vectors(&vs, "arc_over_long_edge")
}

/// `(sin x, cos x)` for `|x| <= 0.6` from fixed Taylor polynomials (error below 1e-16) in
/// basic IEEE operations only, so the result is the same on every platform.
fn sin_cos_small(x: f64) -> (f64, f64) {
    let x2 = x * x;
    // sin: x (1 - x2/3! (1 - x2/(4*5) (1 - ...))) written as Horner in x2
    let mut s = 1.0;
    let mut c = 1.0;
    for k in (1..=11).rev() {
        let (k2, k2p) = ((2 * k) as f64, (2 * k + 1) as f64);
        s = 1.0 - x2 / (k2 * k2p) * s;
        c = 1.0 - x2 / ((k2 - 1.0) * k2) * c;
    }
    (x * s, c)
}

fn gcd(mut a: i64, mut b: i64) -> i64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.abs()
}

/// The `k` shortest primitive lattice vectors `(a, b)` with `a > 0` and direction strictly
/// inside `(-60, 60)` degrees (`b^2 < 3 a^2`), symmetric under `b -> -b` (with `(1, 0)` when
/// `k` is odd), sorted by angle.
fn tip_vectors(k: usize) -> Vec<(i64, i64)> {
    let half = k / 2;
    let mut radius = ((k as f64 / 0.6).sqrt() as i64).max(2) + 2;
    loop {
        let r2 = radius * radius;
        let mut cand: Vec<(i64, i64)> = Vec::new();
        for a in 1..=radius {
            let mut b = 1;
            while b * b < 3 * a * a && a * a + b * b <= r2 {
                if gcd(a, b) == 1 {
                    cand.push((a, b));
                }
                b += 1;
            }
        }
        if cand.len() >= half {
            cand.sort_unstable_by_key(|&(a, b)| (a * a + b * b, a, b));
            cand.truncate(half);
            let mut out: Vec<(i64, i64)> = Vec::with_capacity(k);
            out.extend(cand.iter().map(|&(a, b)| (a, -b)));
            if k % 2 == 1 {
                out.push((1, 0));
            }
            out.extend(cand.iter().copied());
            out.sort_unstable_by(|&p, &q| angle_cmp(p, q));
            return out;
        }
        radius = radius * 3 / 2 + 1;
    }
}

/// The "pizza slice" family (SPEC 5): a circular arc of long edges (the crust) whose centre
/// of curvature carries a rounded tip of many tiny edges; every long crust edge's band (the
/// strip of points projecting onto it) holds the whole tip. Exactly `n` vertices, symmetric
/// about a vertical line.
///
/// Construction, all in integers: the slice has an opening angle of 60 degrees. The tip is the
/// chain of the `k` shortest primitive lattice vectors pointing within 60 degrees of the +x
/// axis, sorted by angle (a lattice polygon of diameter about `k^1.5`). The crust is `m` chords
/// `round(A (cos psi_j, sin psi_j))` with `psi_j` evenly spaced in `(150, 210)` degrees
/// (`sin`/`cos` by a fixed Taylor polynomial), `A` at least `4 m / (pi/3)` so that the rounded
/// directions still increase strictly, and large enough that the bounding box of the tip lies
/// inside every crust edge's band (checked exactly; `A` is doubled until it does). Two long
/// sides `(w, h)` and `(w, -h)`, `h = floor(sqrt(3) w)`, close the polygon from the tip to
/// the ends of the crust. Normally `m = (n - 2) / 2` and `k = n - 2 - m`; for large `n`
/// (above about 10^6) `k` is lowered, and if that is not enough, `m`, until every coordinate
/// fits below 2^52 (checked exactly). Building takes about 0.3 s at 10^6 and 3 s at 10^7
/// vertices (release build), up to a minute near `MAX_VERTICES`.
///
/// Scanning each crust edge's whole range of band edges costs `m k`, about `n^2 / 4`, while
/// the pairs stay O(n): a tip edge's band is a thin radial strip meeting one or two crust
/// edges.
///
/// # Errors
/// [`Error::InvalidInput`] when `n < 4` or `n > MAX_VERTICES`.
///
/// # Examples
/// ```
/// use fingertrack_core::{random::pizza_slice, Polygon};
/// let p = Polygon::new(&pizza_slice(40).unwrap()).unwrap();
/// assert_eq!(p.n(), 40);
/// assert!(p.is_convex());
/// ```
pub fn pizza_slice(n: usize) -> Result<Vec<[f64; 2]>> {
    check_n(n, 4, "pizza_slice")?;
    let phi = std::f64::consts::FRAC_PI_3;
    let half = (n - 2) / 2;
    // splits (m crust, k tip edges) to try: balanced, then fewer tip edges, then fewer crust
    // edges (a long crust needs long chords, a big tip needs longer ones still)
    let mut splits = vec![];
    let mut k = (n - 2) - half;
    while k > 1 {
        splits.push((n - 2 - k, k));
        k = k * 3 / 4;
    }
    splits.push((n - 3, 1));
    let mut m = half * 3 / 4;
    while m >= 1 {
        splits.push((m, n - 2 - m));
        m = m * 3 / 4;
    }
    for (m, k) in splits {
        if let Some(vs) = pizza_with(m, k, phi) {
            return polygon_from_vectors(&vs, "pizza_slice");
        }
    }
    Err(Error::InvalidInput(format!(
        "pizza_slice({n}): coordinates would exceed 2^52"
    )))
}

/// The pizza slice with `m` crust and `k` tip edges, or None when the coordinates would exceed
/// 2^52.
fn pizza_with(m: usize, k: usize, phi: f64) -> Option<Vec<(i64, i64)>> {
    const LIMIT: f64 = 2_251_799_813_685_248.0; // 2^51
    let (mf, kf) = (m as f64, k as f64);
    // skip hopeless splits before building anything: the tip's diameter is about k^1.5
    let tip_estimate = 0.4 * kf * kf.sqrt();
    if (8.0 * tip_estimate + 6.0 * mf / phi + 2.0 * mf) * mf / phi > 2.0 * LIMIT {
        return None;
    }
    let tip = tip_vectors(k);
    // tip vertices relative to its first vertex, and their bounding box
    let (mut x, mut y) = (0i64, 0i64);
    let (mut bx0, mut bx1, mut by0, mut by1) = (0i64, 0i64, 0i64, 0i64);
    for &(a, b) in &tip {
        x += a;
        y += b;
        bx0 = bx0.min(x);
        bx1 = bx1.max(x);
        by0 = by0.min(y);
        by1 = by1.max(y);
    }
    let tip_sum_x = x;
    let diam = ((bx1 - bx0) + (by1 - by0)) as f64;
    let mut amp = (8.0 * diam + 6.0 * mf / phi + 2.0 * mf + 16.0).ceil();
    loop {
        // a quick estimate first (crust radius about amp m / phi); `fits` checks exactly
        if amp * mf / phi * 1.5 + diam > LIMIT {
            return None;
        }
        let step = phi / (2.0 * mf);
        let mut crust: Vec<(i64, i64)> = Vec::with_capacity(m);
        for j in 0..m {
            // psi_j = pi + delta_j, delta_j = (2j + 1 - m) phi / (2m), exactly antisymmetric
            let delta = (2.0 * j as f64 + 1.0 - mf) * step;
            let (s, c) = sin_cos_small(delta);
            crust.push(((-amp * c).round() as i64, (-amp * s).round() as i64));
        }
        let crust_sum_x: i64 = crust.iter().map(|v| v.0).sum();
        let total = tip_sum_x + crust_sum_x; // < 0; sides add 2w
        let w2 = -total;
        // make the closing x-sum even by doubling every vector if needed
        let scale = if w2 % 2 == 0 { 1 } else { 2 };
        let w = w2 * scale / 2;
        let h = isqrt(3 * i128::from(w) * i128::from(w));
        let h = i64::try_from(h).ok()?;
        let sc = |v: (i64, i64)| (v.0 * scale, v.1 * scale);
        let mut vs: Vec<(i64, i64)> = Vec::with_capacity(m + k + 2);
        vs.extend(tip.iter().map(|&v| sc(v)));
        vs.push((w, h));
        vs.extend(crust.iter().map(|&v| sc(v)));
        vs.push((w, -h));
        if tip_in_every_crust_band(&vs, k, m, scale, (bx0, bx1, by0, by1)) {
            return fits(&vs).then_some(vs);
        }
        amp *= 2.0;
    }
}

/// Do the vertices of the vectors placed end to end span at most 2^52 in x and in y?
fn fits(vs: &[(i64, i64)]) -> bool {
    let (mut x, mut y) = (0i128, 0i128);
    let (mut x0, mut x1, mut y0, mut y1) = (0i128, 0i128, 0i128, 0i128);
    for &(a, b) in vs {
        x += i128::from(a);
        y += i128::from(b);
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let limit = i128::from(MAX_COORDINATE);
    x1 - x0 <= limit && y1 - y0 <= limit
}

/// Does the bounding box of the tip (vertices 0..=k, relative offsets given unscaled) lie in
/// the closed band of every crust edge? Exact in i128.
fn tip_in_every_crust_band(
    vs: &[(i64, i64)],
    k: usize,
    m: usize,
    scale: i64,
    bbox: (i64, i64, i64, i64),
) -> bool {
    let (bx0, bx1, by0, by1) = bbox;
    let corners =
        [(bx0, by0), (bx0, by1), (bx1, by0), (bx1, by1)].map(|c| (c.0 * scale, c.1 * scale));
    // vertex positions relative to the first tip vertex
    let mut pos: (i64, i64) = (0, 0);
    for v in &vs[..=k] {
        pos = (pos.0 + v.0, pos.1 + v.1);
    }
    // pos is now the start of the first crust edge (index k + 1)
    for e in &vs[k + 1..k + 1 + m] {
        let d = *e;
        let dd = dot(d, d);
        for &c in &corners {
            let val = dot((c.0 - pos.0, c.1 - pos.1), d);
            if val < 0 || val > dd {
                return false;
            }
        }
        pos = (pos.0 + d.0, pos.1 + d.1);
    }
    true
}

fn isqrt(x: i128) -> i128 {
    if x <= 0 {
        return 0;
    }
    let mut r = (x as f64).sqrt() as i128;
    while r * r > x {
        r -= 1;
    }
    while (r + 1) * (r + 1) <= x {
        r += 1;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Polygon;

    #[test]
    fn splitmix_reference_stream() {
        // first outputs of SplitMix64 for seed 1234567 (reference implementation by Vigna)
        let mut r = SplitMix64::new(1234567);
        let want = [
            6457827717110365317u64,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for w in want {
            assert_eq!(r.next_u64(), w);
        }
    }

    #[test]
    fn below_is_in_range_and_covers_it() {
        let mut r = SplitMix64::new(3);
        let mut seen = [false; 7];
        for _ in 0..1000 {
            let x = r.below(7) as usize;
            seen[x] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn random_polygons_are_strictly_convex_with_n_vertices() {
        for n in [3usize, 4, 5, 8, 13, 100, 1000] {
            for seed in 0..20u64 {
                let v = random_convex_polygon(n, seed).unwrap();
                assert_eq!(v.len(), n);
                let p = Polygon::new(&v).unwrap();
                assert_eq!(p.n(), n);
                assert!(p.is_convex() && !p.input_reversed());
            }
        }
    }

    #[test]
    fn families_are_strictly_convex_with_n_vertices() {
        for n in [3usize, 4, 5, 6, 7, 50, 501, 2000] {
            let p = Polygon::new(&arc_over_long_edge(n).unwrap()).unwrap();
            assert_eq!(p.n(), n);
            assert!(p.is_convex() && !p.input_reversed());
            if n >= 4 {
                let p = Polygon::new(&pizza_slice(n).unwrap()).unwrap();
                assert_eq!(p.n(), n);
                assert!(p.is_convex() && !p.input_reversed());
            }
        }
    }

    #[test]
    fn taylor_sin_cos() {
        for k in -60..=60 {
            let x = k as f64 * 0.01;
            let (s, c) = sin_cos_small(x);
            assert!(
                (s - x.sin()).abs() < 2e-16 && (c - x.cos()).abs() < 2e-16,
                "{x}"
            );
        }
    }
}
