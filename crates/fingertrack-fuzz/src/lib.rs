//! Fuzz target bodies of fingertrack (issue 6).
//!
//! Each public function decodes a byte string into inputs of the core (polygons, options,
//! grips; including adversarial values: lattice points, repeated points, `1e±300`,
//! subnormals, NaN, infinities, values one ulp apart) and asserts the **allowed outcomes**:
//! `Ok` with finite outputs and the documented invariants, or a typed [`Error`]. Anything
//! else (a panic, a NaN, a broken invariant) panics here, which is what a fuzzer reports.
//!
//! The same bodies run in two ways:
//! - by hand with libFuzzer: `cd fuzz && cargo +nightly fuzz run <target>` (targets
//!   `polygon`, `pairing`, `cycle`, `grip`; see `docs/reliability.md`);
//! - in `cargo test --workspace` on the stable toolchain: `tests/short.rs` runs each body
//!   over the committed seed corpus `fuzz/corpus/<target>/` and a few thousand inputs from a
//!   seeded SplitMix64 generator.
//!
//! # Examples
//! ```
//! // any bytes are a valid input; a body returns normally unless it found a bug
//! fingertrack_fuzz::polygon(b"\x01\x03\x00\x00\x06\x00\x02\x05");
//! fingertrack_fuzz::pairing(&[]);
//! fingertrack_fuzz::cycle(&[0xff; 40]);
//! fingertrack_fuzz::grip(b"grip");
//! ```

#![warn(missing_docs)]

use fingertrack_core::analysis::{analyze, AnalysisOptions, Verdict};
use fingertrack_core::cycle::{check_walk, search_cycles, step_graph, Proof, SearchOptions};
use fingertrack_core::geometry::Point;
use fingertrack_core::grip::{Direction, Grip, GripOptions, Role};
use fingertrack_core::pairing::{pairing_graph, strict_pairs, Method, Pair, PairingOptions, Rule};
use fingertrack_core::predicates::{on_segment, orient};
use fingertrack_core::{Error, Polygon, PolygonOptions};
use std::f64::consts::PI;
use std::sync::Arc;

/// A known defect of `Polygon::diameter` (see `check_polygon`), tolerated while true.
pub const KNOWN_DIAMETER_BUG: bool = false;

/// A known defect of `Polygon::area` (see `check_polygon`), tolerated while true.
pub const KNOWN_AREA_SIGN_BUG: bool = false;

/// Special doubles the decoder picks from.
pub const SPECIAL: [f64; 24] = [
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    1e-320,
    2.2250738585072014e-308,
    2.225073858507201e-308,
    1e-300,
    -1e-300,
    1e-170,
    1e-160,
    1e200,
    1e300,
    -1e300,
    5.99231045e307,
    1.7976931348623157e308,
    -1.7976931348623157e308,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.1,
    1.0 / 3.0,
    0.5,
    1.0,
];

/// A byte reader: every read succeeds (past the end it reads zeros), so any byte string is
/// an input.
#[derive(Debug, Clone)]
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data, pos: 0 }
    }

    /// The next byte (0 past the end).
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    /// The next 8 bytes, little-endian (zero-padded).
    pub fn u64(&mut self) -> u64 {
        let mut v = 0u64;
        for k in 0..8 {
            v |= u64::from(self.u8()) << (8 * k);
        }
        v
    }

    /// A small signed lattice value in `-12..=12`.
    pub fn lattice(&mut self) -> i32 {
        i32::from(self.u8() % 25) - 12
    }

    /// A power of two `2^k`, `k` in `-1074..=1023` (exact scaling: the decisions of a
    /// scaled polygon are those of the unscaled one, unless it underflows).
    pub fn pow2(&mut self) -> f64 {
        let k = i32::from(u16::from(self.u8()) | (u16::from(self.u8()) << 8)) % 2098 - 1074;
        pow2(k)
    }

    /// An adversarial double; `prev` (the values read so far) lets it repeat one exactly or
    /// one ulp away.
    pub fn f64(&mut self, prev: &[f64]) -> f64 {
        match self.u8() % 16 {
            0..=6 => f64::from(self.lattice()),
            7 => prev.last().copied().unwrap_or(0.0),
            8 => SPECIAL[usize::from(self.u8()) % SPECIAL.len()],
            9 => f64::from_bits(self.u64()),
            10 => f64::from(self.lattice()) * self.pow2(),
            11 => {
                // one or a few ulps away from an earlier value
                let base = if prev.is_empty() {
                    f64::from(self.lattice())
                } else {
                    prev[usize::from(self.u8()) % prev.len()]
                };
                let k = i64::from(self.u8() % 7) - 3;
                step_ulps(base, k)
            }
            12 => {
                // a subnormal
                let m = self.u64() & ((1u64 << 52) - 1);
                let v = f64::from_bits(m);
                if self.u8() & 1 == 1 {
                    -v
                } else {
                    v
                }
            }
            13 => f64::from(self.lattice()) + SPECIAL[usize::from(self.u8()) % SPECIAL.len()],
            14 => f64::from(self.lattice()) * 1e300,
            _ => f64::from(self.lattice()) * 1e-300,
        }
    }

    /// A vertex list: raw adversarial doubles, the convex hull or a star-shaped ring of
    /// lattice points (scaled, translated or with a vertex nudged by ulps), or a built-in
    /// part. Up to 10 vertices.
    pub fn coords(&mut self) -> Vec<[f64; 2]> {
        let mode = self.u8() % 8;
        let n = usize::from(self.u8() % 11);
        let mut v: Vec<[f64; 2]> = match mode {
            0 => {
                let mut prev = Vec::new();
                (0..n)
                    .map(|_| {
                        let x = self.f64(&prev);
                        prev.push(x);
                        let y = self.f64(&prev);
                        prev.push(y);
                        [x, y]
                    })
                    .collect()
            }
            1..=3 => {
                let pts: Vec<(i32, i32)> = (0..n.max(3))
                    .map(|_| (self.lattice(), self.lattice()))
                    .collect();
                let ring = if mode == 3 { star(&pts) } else { hull(&pts) };
                ring.into_iter()
                    .map(|(x, y)| [f64::from(x), f64::from(y)])
                    .collect()
            }
            4 => {
                let parts: [&[[f64; 2]]; 5] = [
                    &[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]],
                    &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
                    &[[0.0, 0.0], [4.0, 0.0], [2.0, 1.0], [4.0, 4.0], [0.0, 4.0]],
                    &[[0.0, 0.0], [7.0, 0.0], [9.0, 4.0], [4.0, 8.0], [-1.0, 5.0]],
                    &[[0.0, 1.0], [5e-324, 0.0], [0.0, 0.0]],
                ];
                parts[usize::from(self.u8()) % parts.len()].to_vec()
            }
            _ => {
                // a lattice ring with lattice points repeated or the ring closed
                let pts: Vec<(i32, i32)> = (0..n.max(3))
                    .map(|_| (self.lattice(), self.lattice()))
                    .collect();
                let mut ring: Vec<[f64; 2]> = hull(&pts)
                    .into_iter()
                    .map(|(x, y)| [f64::from(x), f64::from(y)])
                    .collect();
                if !ring.is_empty() {
                    let k = usize::from(self.u8()) % ring.len();
                    let at = usize::from(self.u8()) % (ring.len() + 1);
                    ring.insert(at, ring[k]);
                }
                ring
            }
        };
        // transforms: exact scale, scale by an arbitrary double, translation, ulp nudge,
        // reversal
        let t = self.u8();
        if t & 1 != 0 {
            let s = self.pow2();
            for p in &mut v {
                p[0] *= s;
                p[1] *= s;
            }
        }
        if t & 2 != 0 {
            let s = self.f64(&[]);
            for p in &mut v {
                p[0] *= s;
                p[1] *= s;
            }
        }
        if t & 4 != 0 {
            let (dx, dy) = (self.f64(&[]), self.f64(&[]));
            for p in &mut v {
                p[0] += dx;
                p[1] += dy;
            }
        }
        if t & 8 != 0 && !v.is_empty() {
            let k = usize::from(self.u8()) % v.len();
            let c = usize::from(self.u8() & 1);
            let u = i64::from(self.u8() % 5) - 2;
            v[k][c] = step_ulps(v[k][c], u);
        }
        if t & 16 != 0 {
            v.reverse();
        }
        v
    }

    /// A polygon from [`Bytes::coords`] (merging collinear vertices or not); `None` when the
    /// core rejects it (with a typed error, checked by [`check_polygon`]).
    pub fn polygon(&mut self) -> Option<Polygon> {
        let coords = self.coords();
        let merge = self.u8() & 1 == 1;
        check_polygon(&coords, merge).ok()
    }
}

/// `2^k` for `k` in `-1074..=1023`, exactly.
pub fn pow2(k: i32) -> f64 {
    if k >= -1022 {
        f64::from_bits(((k + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << (k + 1074))
    }
}

/// `x` moved by `k` ulps (towards +inf for `k > 0`); non-finite values are kept.
pub fn step_ulps(x: f64, k: i64) -> f64 {
    let mut y = x;
    for _ in 0..k.unsigned_abs() {
        if !y.is_finite() {
            break;
        }
        y = if k > 0 { y.next_up() } else { y.next_down() };
    }
    y
}

/// Andrew's monotone chain over exact integers (strictly convex hull, CCW).
fn hull(pts: &[(i32, i32)]) -> Vec<(i32, i32)> {
    let mut p: Vec<(i32, i32)> = pts.to_vec();
    p.sort_unstable();
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (i32, i32), a: (i32, i32), b: (i32, i32)| {
        i64::from(a.0 - o.0) * i64::from(b.1 - o.1) - i64::from(a.1 - o.1) * i64::from(b.0 - o.0)
    };
    let mut lower: Vec<(i32, i32)> = Vec::new();
    for &q in &p {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], q) <= 0 {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<(i32, i32)> = Vec::new();
    for &q in p.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], q) <= 0 {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The distinct points sorted by angle about their mean: a star-shaped ring (often simple,
/// often not convex).
fn star(pts: &[(i32, i32)]) -> Vec<(i32, i32)> {
    let mut p: Vec<(i32, i32)> = pts.to_vec();
    p.sort_unstable();
    p.dedup();
    let n = p.len().max(1) as f64;
    let cx = p.iter().map(|q| f64::from(q.0)).sum::<f64>() / n;
    let cy = p.iter().map(|q| f64::from(q.1)).sum::<f64>() / n;
    p.sort_by(|a, b| {
        let ta = (f64::from(a.1) - cy).atan2(f64::from(a.0) - cx);
        let tb = (f64::from(b.1) - cy).atan2(f64::from(b.0) - cx);
        ta.total_cmp(&tb)
    });
    p
}

/// A typed error carries a non-empty message (every [`Error`] is typed; a panic is the
/// only untyped outcome).
fn check_err(e: &Error) {
    assert!(
        !e.to_string().is_empty(),
        "an error without a message: {e:?}"
    );
}

fn finite(p: &Point) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

fn not_nan(x: f64) -> bool {
    !x.is_nan()
}

/// Builds a polygon and checks it: on `Ok`, `n >= 3`, finite vertices taken from the input,
/// canonical CCW order that validates again to itself, an exact convexity flag, positive
/// non-NaN area, diameter and edge lengths, input indices in range; on `Err`, a typed error.
pub fn check_polygon(coords: &[[f64; 2]], merge: bool) -> Result<Polygon, Error> {
    let r = Polygon::with_options(
        coords,
        PolygonOptions {
            merge_collinear: merge,
        },
    );
    let p = match r {
        Ok(p) => p,
        Err(e) => {
            check_err(&e);
            return Err(e);
        }
    };
    let n = p.n();
    assert!(
        n >= 3 && n <= coords.len(),
        "n = {n} from {} inputs",
        coords.len()
    );
    let vs = p.vertices();
    for q in vs {
        assert!(finite(q), "non-finite vertex {q:?}");
        assert!(
            coords.iter().any(|c| c[0].to_bits() == q.x.to_bits()
                && c[1].to_bits() == q.y.to_bits()
                || (c[0] == q.x && c[1] == q.y)),
            "vertex {q:?} is not an input point"
        );
    }
    // exact convexity: every consecutive triple turns left
    let convex = (0..n).all(|i| orient(&vs[i], &vs[(i + 1) % n], &vs[(i + 2) % n]) > 0);
    assert_eq!(p.is_convex(), convex, "is_convex disagrees with orient");
    // the canonical vertices are a valid CCW polygon of their own, unchanged
    let again = Polygon::new(&p.vertices_array()).expect("canonical vertices must validate");
    assert_eq!(
        again.vertices(),
        vs,
        "canonical vertices changed on re-validation"
    );
    assert!(!again.input_reversed());
    // the exact area is positive; its f64 value may underflow to 0 (a subnormal triangle
    // of exact area 2^-1075) or overflow to inf, never be NaN or negative
    // the exact area is positive; its f64 value may underflow to 0 (a subnormal triangle of
    // exact area 2^-1075) or overflow to inf, never be NaN or negative
    let area = p.area();
    // KNOWN (polygon.rs, core-perf; fuzz/regressions/polygon/negative_area): the exact
    // shoelace terms lose their error parts in the subnormal range and a sliver of exact
    // area ~1e-327 came out as -9.6e-316; tolerated (below 1e-300 in magnitude) while
    // KNOWN_AREA_SIGN_BUG
    assert!(
        area >= 0.0 || (KNOWN_AREA_SIGN_BUG && area.abs() < 1e-300),
        "area {area}"
    );
    // the diameter is at least the longest edge, positive, never NaN (inf only beyond f64)
    let diam = p.diameter();
    assert!(diam > 0.0, "diameter {diam}");
    for i in 0..n {
        let l = p.edge_length(i);
        assert!(not_nan(l) && l > 0.0, "edge length {l} of edge {i}");
        // KNOWN (polygon.rs, core-perf; fuzz/regressions/polygon/diameter_below_edge and
        // the ignored test in crates/fingertrack-core/tests/reliability.rs): the calipers of
        // `diameter` can miss the longest chord of a hull with a 1e-192 edge among 1e-175
        // ones; checked only when KNOWN_DIAMETER_BUG is false
        if !KNOWN_DIAMETER_BUG {
            assert!(
                diam >= l * (1.0 - 1e-12),
                "diameter {diam} below edge {i}'s length {l}"
            );
        }
        assert!(p.input_index(i) < coords.len());
    }
    Ok(p)
}

/// Fuzz target `polygon`: validation (SPEC 2) on adversarial vertex lists.
pub fn polygon(data: &[u8]) {
    let mut b = Bytes::new(data);
    let coords = b.coords();
    let merge = b.u8() & 1 == 1;
    let r = check_polygon(&coords, merge);
    if r.is_ok() && !merge {
        // without merging, a valid polygon keeps every distinct input vertex
        let mut distinct: Vec<[u64; 2]> = coords
            .iter()
            .map(|c| [(c[0] + 0.0).to_bits(), (c[1] + 0.0).to_bits()])
            .collect();
        distinct.sort_unstable();
        distinct.dedup();
        if let Ok(p) = &r {
            assert_eq!(
                p.n(),
                distinct.len(),
                "vertices dropped without merge_collinear"
            );
        }
    }
}

fn check_pair(p: &Polygon, q: &Pair) {
    let n = p.n();
    assert!(q.i < q.j && q.j < n, "pair ({}, {}) of n = {n}", q.i, q.j);
    assert_eq!(q.parallel, q.theta.is_none());
    assert_eq!(q.parallel, q.apex.is_none());
    if let Some(t) = q.theta {
        assert!(
            (0.0..=PI).contains(&t),
            "theta {t} of pair ({}, {})",
            q.i,
            q.j
        );
        if q.strict {
            assert!(
                t <= PI / 2.0,
                "strict pair ({}, {}) with theta {t}",
                q.i,
                q.j
            );
        }
    }
    if let Some(a) = q.apex {
        assert!(
            not_nan(a.x) && not_nan(a.y),
            "NaN apex of ({}, {})",
            q.i,
            q.j
        );
    }
    for r in [q.range_i, q.range_j, q.rho_interval, q.length_interval]
        .into_iter()
        .flatten()
    {
        assert!(
            not_nan(r.0) && not_nan(r.1),
            "NaN range of ({}, {}): {q:?}",
            q.i,
            q.j
        );
    }
    assert_eq!(q.strict, q.rho_interval.is_some());
    assert_eq!(q.strict, q.length_interval.is_some());
}

fn ids(v: &[Pair]) -> Vec<(usize, usize)> {
    v.iter().map(|q| (q.i, q.j)).collect()
}

/// Fuzz target `pairing`: every method gives the same pairing graph (SPEC 5), the strict
/// fast path agrees with it, `Pair::of` agrees with every record, no NaN outside the
/// documented `None`s; a bad `min_theta` is a typed error.
pub fn pairing(data: &[u8]) {
    let mut b = Bytes::new(data);
    let Some(p) = b.polygon() else { return };
    let restricted = b.u8() & 1 == 1;
    let min_theta = match b.u8() % 4 {
        0 | 1 => 0.0,
        2 => f64::from(b.u8()) / 64.0,
        _ => b.f64(&[]),
    };
    let strict = strict_pairs(&p).expect("strict_pairs of a valid polygon");
    for rule in [Rule::Strict, Rule::Literal] {
        let opts = |method| PairingOptions {
            rule,
            method,
            restricted,
            min_theta,
        };
        let all = pairing_graph(&p, &opts(Method::AllPairs));
        let auto = pairing_graph(&p, &opts(Method::Auto));
        let bin = pairing_graph(&p, &opts(Method::BinarySearch));
        if !(min_theta.is_finite() && min_theta >= 0.0) {
            for r in [&all, &auto, &bin] {
                assert!(
                    matches!(r, Err(Error::InvalidInput(_))),
                    "min_theta = {min_theta} accepted"
                );
            }
            continue;
        }
        let all = all.expect("all_pairs on a valid polygon");
        let auto = auto.expect("auto on a valid polygon");
        for q in all.iter().chain(&auto) {
            check_pair(&p, q);
        }
        assert_eq!(all, auto, "all_pairs and auto differ ({rule:?})");
        match bin {
            Ok(bin) => {
                assert!(p.is_convex());
                assert_eq!(all, bin, "all_pairs and binary_search differ ({rule:?})");
            }
            Err(e) => {
                assert!(
                    !p.is_convex(),
                    "binary_search failed on a convex polygon: {e}"
                );
                assert!(matches!(e, Error::NotConvex { .. }));
            }
        }
        for q in &all {
            let mut exact = Pair::of(&p, q.j, q.i).expect("Pair::of a listed pair");
            if q.strict != exact.strict {
                // only min_theta may demote a strict pair
                assert!(exact.strict && exact.theta.unwrap_or(0.0) < min_theta);
                exact.strict = false;
                exact.rho_interval = None;
                exact.length_interval = None;
            }
            assert_eq!(&exact, q, "Pair::of differs from the graph's record");
        }
        if min_theta == 0.0 {
            let listed: Vec<(usize, usize)> = match rule {
                Rule::Strict => ids(&all),
                Rule::Literal => all
                    .iter()
                    .filter(|q| q.strict)
                    .map(|q| (q.i, q.j))
                    .collect(),
            };
            assert_eq!(
                listed, strict,
                "strict_pairs differs from the {rule:?} graph"
            );
        }
        if rule == Rule::Literal && restricted {
            assert!(all.iter().all(|q| !q.parallel));
        }
        if rule == Rule::Strict {
            assert!(all.iter().all(|q| q.strict));
        }
    }
}

/// Fuzz target `cycle`: the cycle search and the analysis (SPEC 6): every certificate has
/// finite fields, positive step angles, non-negative slack, a schedule of the right size,
/// and re-checks as feasible; the analysis agrees with the search; the step graph's angles
/// lie in `(0, pi/2)`.
pub fn cycle(data: &[u8]) {
    let mut b = Bytes::new(data);
    let Some(p) = b.polygon() else { return };
    let max_length = usize::from(b.u8() % 8);
    let budget = match b.u8() % 3 {
        0 => None,
        1 => Some(u64::from(b.u8()) * 16),
        _ => Some(20_000),
    };
    let n = p.n();
    let strict = strict_pairs(&p).expect("strict_pairs of a valid polygon");
    match step_graph(&p) {
        Ok(sg) => {
            assert_eq!(
                sg.nodes.len(),
                2 * strict.len(),
                "step graph nodes vs strict pairs"
            );
            for node in &sg.nodes {
                let t = node.theta;
                assert!(
                    t > 0.0 && t < PI / 2.0,
                    "step theta {t} at {:?}",
                    node.edges
                );
                assert!(not_nan(node.apex.x) && not_nan(node.apex.y));
                let (lo, hi) = node.rho_interval;
                assert!(
                    not_nan(lo) && not_nan(hi),
                    "NaN rho interval at {:?}",
                    node.edges
                );
            }
        }
        Err(e) => check_err(&e),
    }
    let sopts = SearchOptions {
        max_length,
        budget,
        ..SearchOptions::default()
    };
    let s = match search_cycles(&p, &sopts) {
        Ok(s) => s,
        Err(e) => {
            check_err(&e);
            return;
        }
    };
    assert_eq!(s.stats.n_pairs, strict.len());
    if s.proof != Proof::None {
        assert!(s.cycles.is_empty(), "a proof and a cycle");
    }
    for c in &s.cycles {
        let m = c.len();
        assert!(m >= 3 && m <= max_length.max(3), "cycle of length {m}");
        assert!(c.edges.iter().all(|&e| e < n));
        assert_eq!(c.edges.iter().min(), c.edges.first());
        for (what, len) in [
            ("apexes", c.apexes.len()),
            ("step_angles", c.step_angles.len()),
            ("apex_distances", c.apex_distances.len()),
            ("landing_distances", c.landing_distances.len()),
            ("grip_centres", c.grip_centres.len()),
            ("schedule", c.schedule.len()),
            ("slack.steps", c.slack.steps.len()),
        ] {
            assert_eq!(len, m, "{what} has {len} entries for m = {m}");
        }
        assert!(c.apexes.iter().all(finite), "apexes {:?}", c.apexes);
        assert!(
            c.grip_centres.iter().all(finite),
            "grip centres {:?}",
            c.grip_centres
        );
        for &t in &c.step_angles {
            assert!(t > 0.0 && t < PI / 2.0, "step angle {t}");
        }
        for &r in &c.apex_distances {
            assert!(r.is_finite() && r > 0.0, "apex distance {r}");
        }
        for &x in &c.landing_distances {
            assert!(x.is_finite() && x >= 0.0, "landing distance {x}");
        }
        assert!(c.rotation_per_lap.is_finite() && c.rotation_per_lap > 0.0);
        let sl = &c.slack;
        assert!(
            sl.value.is_finite() && sl.value >= 0.0,
            "slack {}",
            sl.value
        );
        assert!(not_nan(sl.min_margin) && sl.min_margin >= 0.0);
        for st in &sl.steps {
            for v in [
                st.fixed_lower,
                st.fixed_upper,
                st.tracker_lower,
                st.tracker_upper,
            ] {
                assert!(not_nan(v) && v >= 0.0, "step margin {v}: {st:?}");
            }
        }
        assert_eq!(c.fingers, if m == 3 { 3 } else { 4 });
        for step in &c.schedule {
            for contact in step.fixed.iter().chain([&step.tracker, &step.place]) {
                assert!(finite(&contact.point) && contact.edge < n);
                assert!(contact.finger < c.fingers);
            }
        }
        let again = check_walk(&p, &c.edges).expect("check_walk of a valid polygon");
        assert!(
            again.is_feasible(),
            "a found cycle {:?} re-checks as {again:?}",
            c.edges
        );
    }
    let aopts = AnalysisOptions { max_length, budget };
    match analyze(&p, &aopts) {
        Ok(a) => {
            assert_eq!(a.n_pairs, strict.len());
            match a.verdict {
                Verdict::Rotatable => {
                    let c = a.cycle.as_ref().expect("rotatable without a certificate");
                    assert_eq!(Some(c), s.cycles.first(), "analysis and search differ");
                }
                Verdict::NotRotatable => {
                    assert!(a.cycle.is_none() && s.cycles.is_empty());
                }
                Verdict::Unknown => assert!(a.cycle.is_none()),
            }
            if !s.cycles.is_empty() {
                assert_eq!(a.verdict, Verdict::Rotatable);
            }
        }
        Err(e) => check_err(&e),
    }
}

/// Fuzz target `grip`: grips (SPEC 3) with adversarial contacts, tolerances and angles:
/// on `Ok`, finite centre, apex, circle, `rho > 0`, an apex angle in `(0, pi)`, non-negative
/// limits and block angles, finite poses and contacts at finite angles, a finite Prop 2.5
/// vector, contacts on their closed edges exactly when `on_edge_tol = 0`; else a typed error.
pub fn grip(data: &[u8]) {
    let mut b = Bytes::new(data);
    let Some(p) = b.polygon() else { return };
    let p = Arc::new(p);
    let n = p.n();
    let edge = |b: &mut Bytes| {
        let e = b.u8();
        if e == 255 {
            usize::from(b.u8()) + n // out of range
        } else {
            usize::from(e) % n
        }
    };
    let (i, j, k) = (edge(&mut b), edge(&mut b), edge(&mut b));
    let point = |b: &mut Bytes, e: usize| -> Point {
        let (a, c) = p.edge(e % n);
        let s = match b.u8() % 8 {
            0 => 0.0,
            1 => 1.0,
            2 => 0.5,
            3 => f64::from(b.u8()) / 255.0,
            4 => step_ulps(
                if b.u8() & 1 == 0 { 0.0 } else { 1.0 },
                i64::from(b.u8() % 5) - 2,
            ),
            5 => b.f64(&[]),
            _ => {
                // a raw point
                let x = b.f64(&[]);
                let y = b.f64(&[x]);
                return Point::new(x, y);
            }
        };
        let q = a + (c - a) * s;
        if b.u8().is_multiple_of(4) {
            // pushed off the edge line by a tiny or adversarial amount
            let d = b.f64(&[]);
            let nrm = p.inward_normal(e % n);
            Point::new(q.x + d * nrm.x, q.y + d * nrm.y)
        } else {
            q
        }
    };
    let (pi_, pj) = (point(&mut b, i), point(&mut b, j));
    let tol = |b: &mut Bytes| match b.u8() % 6 {
        0 | 1 => fingertrack_core::grip::DEFAULT_ON_EDGE_TOL,
        2 => 0.0,
        3 => 1e-3,
        _ => b.f64(&[]),
    };
    let opts = GripOptions {
        on_edge_tol: tol(&mut b),
        angle_tol: tol(&mut b),
    };
    let g = match Grip::with_options(p.clone(), [(i, pi_), (j, pj)], k, opts) {
        Ok(g) => g,
        Err(e) => {
            check_err(&e);
            assert!(
                matches!(e, Error::InvalidGrip(_) | Error::InvalidInput(_)),
                "grip error of a foreign class: {e:?}"
            );
            return;
        }
    };
    assert!(opts.on_edge_tol.is_finite() && opts.on_edge_tol >= 0.0);
    assert!(opts.angle_tol.is_finite() && opts.angle_tol >= 0.0);
    check_grip(&g, &mut b);
    if opts.on_edge_tol == 0.0 {
        for (c, given) in g.fixed().iter().zip([pi_, pj]) {
            let (a, e) = p.edge(c.edge);
            assert!(
                on_segment(&given, a, e),
                "on_edge_tol = 0 accepted {given:?} off edge {} = ({a:?}, {e:?})",
                c.edge
            );
            assert_eq!(c.point, given);
        }
    }
    // the same grip from its centre: Ok with finite outputs, or a typed error
    match Grip::with_centre(p.clone(), g.centre(), [i, j], k, opts) {
        Ok(h) => check_grip(&h, &mut b),
        Err(e) => check_err(&e),
    }
}

fn check_grip(g: &Grip, b: &mut Bytes) {
    let n = g.polygon().n();
    assert!(finite(&g.centre()), "centre {:?}", g.centre());
    assert!(finite(&g.apex()), "apex {:?}", g.apex());
    let rho = g.rho();
    assert!(rho.is_finite() && rho > 0.0, "rho {rho}");
    let (cc, r) = g.circle();
    // r = rho / 2 rounds to 0 only when rho is the smallest subnormal
    assert!(
        finite(&cc) && r.is_finite() && (r > 0.0 || rho <= pow2(-1074)),
        "circle {cc:?} {r} (rho {rho})"
    );
    let a = g.apex_angle();
    assert!(a > 0.0 && a < PI, "apex angle {a}");
    let (d, h) = g.pusher_circle();
    assert!(
        not_nan(d.x) && not_nan(d.y) && not_nan(h) && h >= 0.0,
        "pusher circle {d:?} {h}"
    );
    let c25 = g.prop25_c();
    assert!(c25.x.is_finite() && c25.y.is_finite(), "prop25_c {c25:?}");
    let mut angles = vec![0.0, 1e-300, -0.25];
    for dir in [Direction::Ccw, Direction::Cw] {
        let l = g.limit(dir);
        assert!(
            not_nan(l.angle) && l.angle >= 0.0,
            "limit {dir} = {}",
            l.angle
        );
        assert_eq!(l.angle.is_finite(), l.reason.is_some());
        if let Some(r) = l.reason {
            assert!(r.edge < n && r.vertex < n, "limit reason {r:?}");
            assert_eq!(r.edge, g.edge_of(r.role));
        }
        if l.angle.is_finite() {
            angles.push(dir.sign() * l.angle);
        }
        for ev in [g.block_candidate(dir), g.block_angle(dir)]
            .into_iter()
            .flatten()
        {
            assert!(
                ev.angle.is_finite() && ev.angle >= 0.0,
                "block {dir} = {}",
                ev.angle
            );
            assert!(ev.role != Role::Tracker && ev.edge < n);
            angles.push(dir.sign() * ev.angle);
        }
    }
    angles.push(b.f64(&angles));
    for phi in angles {
        let pose = g.pose(phi);
        let cs = g.contacts(phi);
        let icr = g.icr(phi);
        let go = g.g_object(phi);
        if phi.is_finite() {
            assert!(
                pose.t.x.is_finite() && pose.t.y.is_finite(),
                "pose({phi}) = {pose:?}"
            );
            assert!(cs.iter().all(finite), "contacts({phi}) = {cs:?}");
            assert!(finite(&icr) && finite(&go), "icr/g({phi})");
            for role in Role::ALL {
                assert!(not_nan(g.foot_parameter(role, phi)));
            }
        }
    }
    for c in g.fixed() {
        match g.sense(&c.point, Some(c.edge)) {
            Ok(s) => assert!((-1..=1).contains(&s)),
            Err(e) => check_err(&e),
        }
    }
    let _ = g.sits_on(Role::Fixed0);
    let _ = g.sits_on(Role::Fixed1);
}
