//! Shadows (SPEC 4, Defs 3.1, 3.2) against an independent exact reference.
//!
//! The reference works in exact rationals and knows nothing of the library's algorithms:
//! for a ray it intersects every edge, sorts the contacts and walks them, testing the
//! midpoint of each gap for membership in the closed polygon (crossing number), so the first
//! exit is the first contact after which the ray is outside. Random polygons come from a
//! seeded generator: convex ones (Valtr, integer coordinates), star-shaped ones (integer
//! grids, small ones full of exact degeneracies), orthogonal histograms.

use fingertrack_core::geometry::Point;
use fingertrack_core::shadow::{
    edge_shadow, edge_shadows, edge_shadows_with, exit_from_ref, exit_refs, exit_refs_with,
    extended_shadow_polygon, normal_exit, normal_exits, normal_exits_with, ExitMethod, ExitRef,
    NormalExit,
};
use fingertrack_core::{Polygon, PolygonOptions};
use num_rational::BigRational as Q;
use num_traits::{Signed, ToPrimitive, Zero};

// ---------------------------------------------------------------------------------------
// seeded generators

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, m: u64) -> u64 {
        self.next() % m
    }
    fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + self.below((hi - lo + 1) as u64) as i64
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn merged(c: &[[f64; 2]]) -> Option<Polygon> {
    Polygon::with_options(
        c,
        PolygonOptions {
            merge_collinear: true,
        },
    )
    .ok()
}

/// Valtr's random convex polygon on the integer lattice (collinear runs merged).
fn valtr(rng: &mut Rng, n: usize, range: i64) -> Option<Polygon> {
    let chain = |rng: &mut Rng| -> Vec<i64> {
        let mut xs: Vec<i64> = (0..n).map(|_| rng.int(0, range)).collect();
        xs.sort();
        let (lo, hi) = (xs[0], xs[n - 1]);
        let (mut a, mut b) = (lo, lo);
        let mut out = Vec::with_capacity(n);
        for &x in &xs[1..n - 1] {
            if rng.below(2) == 0 {
                out.push(x - a);
                a = x;
            } else {
                out.push(b - x);
                b = x;
            }
        }
        out.push(hi - a);
        out.push(b - hi);
        out
    };
    let xs = chain(rng);
    let mut ys = chain(rng);
    for k in (1..ys.len()).rev() {
        let j = rng.below(k as u64 + 1) as usize;
        ys.swap(k, j);
    }
    let mut vecs: Vec<(i64, i64)> = xs
        .into_iter()
        .zip(ys)
        .filter(|&(x, y)| x != 0 || y != 0)
        .collect();
    vecs.sort_by(|a, b| {
        (a.1 as f64)
            .atan2(a.0 as f64)
            .partial_cmp(&(b.1 as f64).atan2(b.0 as f64))
            .unwrap()
    });
    let (mut x, mut y) = (0i64, 0i64);
    let pts: Vec<[f64; 2]> = vecs
        .iter()
        .map(|&(dx, dy)| {
            x += dx;
            y += dy;
            [x as f64, y as f64]
        })
        .collect();
    let p = merged(&pts)?;
    assert!(p.is_convex());
    Some(p)
}

/// A random star-shaped polygon with integer vertices in `[-r, r]^2`.
fn star(rng: &mut Rng, n: usize, r: f64) -> Option<Polygon> {
    let mut ang: Vec<f64> = (0..n).map(|_| rng.unit() * std::f64::consts::TAU).collect();
    ang.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let pts: Vec<[f64; 2]> = ang
        .iter()
        .map(|&a| {
            let rad = r * (0.15 + 0.85 * rng.unit());
            [(rad * a.cos()).round(), (rad * a.sin()).round()]
        })
        .collect();
    merged(&pts)
}

/// An orthogonal histogram polygon: width `w` columns of random heights in `1..=h`.
fn histogram(rng: &mut Rng, w: usize, h: i64) -> Option<Polygon> {
    let hs: Vec<i64> = (0..w).map(|_| rng.int(1, h)).collect();
    let mut pts = vec![[0.0, 0.0], [w as f64, 0.0]];
    for c in (0..w).rev() {
        pts.push([(c + 1) as f64, hs[c] as f64]);
        pts.push([c as f64, hs[c] as f64]);
    }
    // shear by an integer matrix so that normals are not all axis-parallel, sometimes
    let (a, b) = match rng.below(3) {
        0 => (0.0, 0.0),
        1 => (1.0, 0.0),
        _ => (0.0, 2.0),
    };
    let pts: Vec<[f64; 2]> = pts
        .iter()
        .map(|p| [p[0] + a * p[1], p[1] + b * p[0]])
        .collect();
    merged(&pts)
}

// ---------------------------------------------------------------------------------------
// exact reference

#[derive(Clone, Debug, PartialEq)]
struct QP {
    x: Q,
    y: Q,
}

fn q(x: f64) -> Q {
    Q::from_float(x).unwrap()
}
fn qp(p: &Point) -> QP {
    QP {
        x: q(p.x),
        y: q(p.y),
    }
}
fn sub(a: &QP, b: &QP) -> (Q, Q) {
    (&a.x - &b.x, &a.y - &b.y)
}
fn dot(a: &(Q, Q), b: &(Q, Q)) -> Q {
    &a.0 * &b.0 + &a.1 * &b.1
}
fn det(a: &(Q, Q), b: &(Q, Q)) -> Q {
    &a.0 * &b.1 - &a.1 * &b.0
}
fn lerp(a: &QP, b: &QP, t: &Q) -> QP {
    QP {
        x: &a.x + t * (&b.x - &a.x),
        y: &a.y + t * (&b.y - &a.y),
    }
}
fn to_pt(p: &QP) -> Point {
    Point::new(p.x.to_f64().unwrap(), p.y.to_f64().unwrap())
}

struct Ref {
    v: Vec<QP>,
    /// f64 copies, only to skip edges that cannot matter (each skip is justified by a
    /// margin far above f64 rounding)
    f: Vec<Point>,
    tol: f64,
}

#[derive(Debug)]
struct RefExit {
    point: QP,
    at_vertex: Option<usize>,
    edge: usize,
    sigma: Q, // (point - origin) . perp(d)
}

impl Ref {
    fn new(p: &Polygon) -> Self {
        Ref {
            v: p.vertices().iter().map(qp).collect(),
            f: p.vertices().to_vec(),
            tol: 1e-9 * scale_of(p),
        }
    }
    fn n(&self) -> usize {
        self.v.len()
    }
    fn on_segment(&self, x: &QP, k: usize) -> bool {
        let a = &self.v[k];
        let b = &self.v[(k + 1) % self.n()];
        let ab = sub(b, a);
        let ax = sub(x, a);
        det(&ab, &ax).is_zero() && !dot(&ab, &ax).is_negative() && dot(&ab, &ax) <= dot(&ab, &ab)
    }
    fn inside_closed(&self, x: &QP) -> bool {
        let n = self.n();
        let xf = to_pt(x);
        let tol = self.tol;
        let near = |k: usize| {
            let (a, b) = (&self.f[k], &self.f[(k + 1) % n]);
            xf.x >= a.x.min(b.x) - tol
                && xf.x <= a.x.max(b.x) + tol
                && xf.y >= a.y.min(b.y) - tol
                && xf.y <= a.y.max(b.y) + tol
        };
        if (0..n).any(|k| near(k) && self.on_segment(x, k)) {
            return true;
        }
        let mut inside = false;
        for k in 0..n {
            let (af, bf) = (&self.f[k], &self.f[(k + 1) % n]);
            if (af.y > xf.y + tol && bf.y > xf.y + tol) || (af.y < xf.y - tol && bf.y < xf.y - tol)
            {
                continue; // both ends on one side of the horizontal line
            }
            if af.x.max(bf.x) < xf.x - tol {
                continue; // entirely to the left
            }
            let a = &self.v[k];
            let b = &self.v[(k + 1) % n];
            if (a.y > x.y) != (b.y > x.y) {
                let t = (&x.y - &a.y) / (&b.y - &a.y);
                let xc = &a.x + t * (&b.x - &a.x);
                if xc > x.x {
                    inside = !inside;
                }
            }
        }
        inside
    }
    fn locate(&self, x: QP, sigma: Q) -> RefExit {
        let n = self.n();
        if let Some(k) = (0..n).find(|&k| self.v[k] == x) {
            return RefExit {
                point: x,
                at_vertex: Some(k),
                edge: k,
                sigma,
            };
        }
        let k = (0..n)
            .find(|&k| self.on_segment(&x, k))
            .expect("exit on the boundary");
        let _ = &self.f;
        RefExit {
            point: x,
            at_vertex: None,
            edge: k,
            sigma,
        }
    }
    /// First exit of the ray from `o` along perp(v_{j+1} - v_j) (o on the closed polygon,
    /// with the ray entering it).
    fn ray_exit(&self, o: &QP, j: usize) -> RefExit {
        let n = self.n();
        let d = sub(&self.v[(j + 1) % n], &self.v[j]);
        let m = (-d.1.clone(), d.0.clone());
        let mm = dot(&m, &m);
        let sig = |x: &QP| dot(&sub(x, o), &m);
        let mut contacts: Vec<Q> = Vec::new();
        let of = to_pt(o);
        let df = self.f[(j + 1) % n] - self.f[j];
        let dl = df.norm();
        for k in 0..n {
            // skip edges whose ends are clearly on one side of the ray's line
            let (af, bf) = (&self.f[k], &self.f[(k + 1) % n]);
            let (sa, sb) = ((af - of).dot(&df) / dl, (bf - of).dot(&df) / dl);
            if (sa > self.tol && sb > self.tol) || (sa < -self.tol && sb < -self.tol) {
                continue;
            }
            let a = &self.v[k];
            let b = &self.v[(k + 1) % n];
            let al = dot(&sub(a, o), &d);
            let be = dot(&sub(b, o), &d);
            if al.is_zero() {
                contacts.push(sig(a));
            }
            if be.is_zero() {
                contacts.push(sig(b));
            }
            if (al.is_positive() && be.is_negative()) || (al.is_negative() && be.is_positive()) {
                let t = &al / (&al - &be);
                contacts.push(sig(&lerp(a, b, &t)));
            }
        }
        contacts.retain(|s| s.is_positive());
        contacts.sort();
        contacts.dedup();
        let at = |s: &Q| QP {
            x: &o.x + s / &mm * &m.0,
            y: &o.y + s / &mm * &m.1,
        };
        for (idx, s) in contacts.iter().enumerate() {
            let next = if idx + 1 < contacts.len() {
                contacts[idx + 1].clone()
            } else {
                s + Q::from_integer(1.into())
            };
            let mid = (s + &next) / Q::from_integer(2.into());
            if !self.inside_closed(&at(&mid)) {
                return self.locate(at(s), s.clone());
            }
        }
        panic!("the ray never leaves")
    }
    /// Def 3.1 exit of the normal of edge i at v_i / v_{i+1} with the SPEC acute/right rule.
    fn normal_exit(&self, i: usize, from_end: bool) -> RefExit {
        let n = self.n();
        let w = if from_end { (i + 1) % n } else { i };
        let prev = &self.v[(w + n - 1) % n];
        let next = &self.v[(w + 1) % n];
        let o = &self.v[w];
        let convex = det(&sub(o, prev), &sub(next, o)).is_positive();
        if convex && !dot(&sub(prev, o), &sub(next, o)).is_negative() {
            return RefExit {
                point: o.clone(),
                at_vertex: Some(w),
                edge: w,
                sigma: Q::zero(),
            };
        }
        self.ray_exit(&o.clone(), i)
    }
    /// s*(x)·|d| for the point of edge i at parameter t in (0, 1).
    fn exit_at(&self, i: usize, t: &Q) -> RefExit {
        let n = self.n();
        let o = lerp(&self.v[i], &self.v[(i + 1) % n], t);
        self.ray_exit(&o, i)
    }
}

fn scale_of(p: &Polygon) -> f64 {
    p.vertices()
        .iter()
        .map(|v| v.x.abs().max(v.y.abs()))
        .fold(0.0, f64::max)
        .max(p.diameter())
}

fn check_exit(p: &Polygon, r: &Ref, i: usize, from_end: bool, got: &NormalExit, what: &str) {
    let want = r.normal_exit(i, from_end);
    let ctx = format!(
        "{what}: edge {i} from_end {from_end} poly {:?}",
        p.vertices_array()
    );
    assert_eq!(got.at_vertex, want.at_vertex, "at_vertex, {ctx}");
    assert_eq!(got.edge, want.edge, "edge, {ctx}");
    let wp = to_pt(&want.point);
    let tol = 1e-12 * scale_of(p);
    assert!(
        (got.point - wp).norm() <= tol,
        "point {:?} vs {:?}, {ctx}",
        got.point,
        wp
    );
    if want.at_vertex.is_some() {
        assert_eq!(got.point, wp, "{ctx}");
    }
    let len = p.edge_length(i);
    let wd = want.sigma.to_f64().unwrap() / len;
    assert!(
        (got.distance - wd).abs() <= tol,
        "distance {} vs {wd}, {ctx}",
        got.distance
    );
}

fn check_all_exits(p: &Polygon, what: &str) {
    let r = Ref::new(p);
    let auto = normal_exits(p);
    let methods: &[ExitMethod] = if p.is_convex() {
        &[
            ExitMethod::BinarySearch,
            ExitMethod::Sweep,
            ExitMethod::Bvh,
            ExitMethod::Scan,
        ]
    } else {
        &[ExitMethod::Bvh, ExitMethod::Scan]
    };
    for &m in methods {
        assert_eq!(
            normal_exits_with(p, m).unwrap(),
            auto,
            "{what}: method {m:?}"
        );
        let refs = exit_refs_with(p, m).unwrap();
        for (i, (r, (l, rt))) in refs.iter().zip(&auto).enumerate() {
            assert_eq!(*r, [ExitRef::of(l), ExitRef::of(rt)], "{what}: refs, {m:?}");
            assert_eq!(exit_from_ref(p, i, false, r[0]), *l);
            assert_eq!(exit_from_ref(p, i, true, r[1]), *rt);
        }
    }
    assert_eq!(exit_refs(p).len(), p.n());
    let n = p.n();
    let shadows = edge_shadows(p);
    for (i, (l, rt)) in auto.iter().enumerate() {
        check_exit(p, &r, i, false, l, what);
        check_exit(p, &r, i, true, rt, what);
        assert_eq!(*l, normal_exit(p, i, false));
        assert_eq!(*rt, normal_exit(p, i, true));
        // indices are taken mod n
        assert_eq!(*rt, normal_exit(p, i + 2 * n, true));
        assert_eq!((shadows[i].exit_left, shadows[i].exit_right), (*l, *rt));
    }
    if n <= 12 {
        for (i, s) in shadows.iter().enumerate() {
            assert_eq!(edge_shadow(p, i + n), *s, "{what}: single shadow {i}");
        }
    }
}

/// The outline crossed with the normal line at parameter t of edge i: exactly one crossing
/// besides the base, at height s*(t).
fn check_outline_sections(p: &Polygon, r: &Ref, i: usize, outline: &[Point], rng: &mut Rng) {
    let n = p.n();
    let v = p.vertices();
    let (a, b) = (v[i], v[(i + 1) % n]);
    let d = b - a;
    let len2 = d.norm_squared();
    let nn = Point::new(-d.y, d.x).coords / len2.sqrt();
    let scale = scale_of(p);
    let us: Vec<f64> = v.iter().map(|x| (x - a).dot(&d) / len2).collect();
    let ctx = format!("edge {i} outline {outline:?} poly {:?}", p.vertices_array());
    assert!(outline.len() >= 3, "{ctx}");
    assert_eq!(outline[0], a, "{ctx}");
    assert_eq!(outline[1], b, "{ctx}");
    for _ in 0..3 {
        let t = 0.02 + 0.96 * rng.unit();
        if us.iter().any(|u| (u - t).abs() < 1e-6) {
            continue;
        }
        let want = r.exit_at(i, &q(t));
        let want_s = want.sigma.to_f64().unwrap() / len2.sqrt();
        let mut hits = Vec::new();
        for k in 1..outline.len() {
            let (x, y) = (outline[k], outline[(k + 1) % outline.len()]);
            let (ux, uy) = ((x - a).dot(&d) / len2, (y - a).dot(&d) / len2);
            if (ux - t) * (uy - t) < 0.0 {
                let f = (t - ux) / (uy - ux);
                let z = x + (y - x) * f;
                hits.push((z - a).dot(&nn));
            }
        }
        assert_eq!(hits.len(), 1, "t {t} hits {hits:?} want {want_s}, {ctx}");
        assert!(
            (hits[0] - want_s).abs() <= 1e-9 * scale,
            "t {t}: outline at {} want {want_s}, {ctx}",
            hits[0]
        );
    }
}

/// Extended polygon: at most 3n, original vertices in order from v_0, each edge's inserted
/// points are exactly the distinct non-vertex exits on it (reference), sorted along it.
/// Returns the number of exits merged away (exact duplicates among non-vertex exits).
fn check_extended(p: &Polygon, r: &Ref) -> usize {
    let n = p.n();
    let x = extended_shadow_polygon(p);
    let m = x.vertices.len();
    assert!(m <= 3 * n);
    assert_eq!(x.parent_edge.len(), m);
    assert_eq!(x.inserted.len(), m);
    assert_eq!(x.flagged.len(), m);
    let mut per_edge: Vec<Vec<QP>> = vec![Vec::new(); n];
    let mut raw = 0;
    for i in 0..n {
        for fe in [false, true] {
            let e = r.normal_exit(i, fe);
            if e.at_vertex.is_none() {
                raw += 1;
                per_edge[e.edge].push(e.point);
            }
        }
    }
    let mut distinct = 0;
    let mut k = 0;
    for (e, pts) in per_edge.iter_mut().enumerate() {
        let a = r.v[e].clone();
        let b = r.v[(e + 1) % n].clone();
        let ab = sub(&b, &a);
        let key = |x: &QP| dot(&sub(x, &a), &ab);
        pts.sort_by_key(|x| key(x));
        pts.dedup();
        distinct += pts.len();
        assert_eq!(x.original[k], Some(e));
        assert!(!x.inserted[k]);
        assert_eq!(x.vertices[k], p.vertices()[e]);
        assert_eq!(x.parent_edge[k], e);
        k += 1;
        for want in pts.iter() {
            assert!(x.inserted[k], "edge {e}");
            assert_eq!(x.parent_edge[k], e);
            let w = to_pt(want);
            assert!(
                (x.vertices[k] - w).norm() <= 1e-12 * scale_of(p),
                "{:?} vs {w:?}",
                x.vertices[k]
            );
            k += 1;
        }
    }
    assert_eq!(k, m);
    assert_eq!(m, n + distinct);
    raw - distinct
}

// ---------------------------------------------------------------------------------------
// tests

/// Test sizes: a quick default; `FT_THOROUGH=1` for a long run.
fn rounds(quick: usize) -> usize {
    match std::env::var("FT_THOROUGH") {
        Ok(v) if v != "0" => quick * 10,
        _ => quick,
    }
}

#[test]
fn convex_random_polygons_match_the_exact_reference() {
    let mut rng = Rng(1);
    let mut tested = 0;
    let mut vertex_exits = 0;
    let total = rounds(40);
    for round in 0..total {
        let n = 3 + (round % 40);
        let range = [6, 40, 1000, 1 << 20][round % 4];
        let Some(p) = valtr(&mut rng, n, range) else {
            continue;
        };
        check_all_exits(&p, "convex");
        vertex_exits += normal_exits(&p)
            .iter()
            .filter(|(l, r)| {
                (l.at_vertex.is_some() && l.distance > 0.0)
                    || (r.at_vertex.is_some() && r.distance > 0.0)
            })
            .count();
        tested += 1;
    }
    assert!(tested == total);
    // the small grids produce exits exactly at far vertices
    assert!(vertex_exits > 3, "{vertex_exits}");
}

#[test]
fn nonconvex_random_polygons_match_the_exact_reference() {
    let mut rng = Rng(2);
    let mut tested = 0;
    let mut big = 0;
    let total = rounds(60);
    for round in 0..total {
        let p = match round % 3 {
            0 => star(&mut rng, 5 + round % 30, 6.0),
            1 => star(&mut rng, 5 + round % 70, 1000.0),
            _ => histogram(&mut rng, 2 + round % 12, 6),
        };
        let Some(p) = p else { continue };
        check_all_exits(&p, "general");
        tested += 1;
        big += (p.n() >= 48) as usize;
    }
    assert!(tested > total / 3, "{tested}");
    assert!(
        big > 0,
        "the BVH path was not exercised by the automatic method"
    );
}

#[test]
fn convex_outlines_equal_the_general_tracer_and_the_definition() {
    let mut rng = Rng(3);
    for round in 0..rounds(30) {
        let Some(p) = valtr(&mut rng, 3 + round % 30, [8, 100, 5000][round % 3]) else {
            continue;
        };
        let a = edge_shadows(&p);
        assert_eq!(a, edge_shadows_with(&p, ExitMethod::BinarySearch).unwrap());
        assert_eq!(a, edge_shadows_with(&p, ExitMethod::Scan).unwrap());
        assert_eq!(a, edge_shadows_with(&p, ExitMethod::Bvh).unwrap());
        let r = Ref::new(&p);
        for (i, s) in a.iter().enumerate() {
            assert_eq!(s.edge, i);
            check_outline_sections(&p, &r, i, &s.vertices, &mut rng);
            // convex: the outline is v_i, v_{i+1}, exit_right, chain, exit_left
            assert!(s.vertices.contains(&s.exit_left.point));
            assert!(s.vertices.contains(&s.exit_right.point));
        }
    }
}

#[test]
fn nonconvex_outlines_are_the_sections_of_the_exit_function() {
    let mut rng = Rng(4);
    let mut tested = 0;
    let total = rounds(60);
    for round in 0..total {
        let p = match round % 3 {
            0 => star(&mut rng, 5 + round % 25, 8.0),
            1 => star(&mut rng, 5 + round % 40, 500.0),
            _ => histogram(&mut rng, 2 + round % 10, 5),
        };
        let Some(p) = p else { continue };
        let a = edge_shadows(&p);
        assert_eq!(a, edge_shadows_with(&p, ExitMethod::Scan).unwrap());
        assert_eq!(a, edge_shadows_with(&p, ExitMethod::Bvh).unwrap());
        let r = Ref::new(&p);
        for (i, s) in a.iter().enumerate() {
            check_outline_sections(&p, &r, i, &s.vertices, &mut rng);
        }
        tested += 1;
    }
    assert!(tested > total / 3, "{tested}");
}

#[test]
fn extended_polygon_matches_the_reference_and_merges_exact_duplicates() {
    let mut rng = Rng(5);
    let mut merges = 0;
    for round in 0..rounds(100) {
        let p = match round % 4 {
            0 => valtr(&mut rng, 3 + round % 30, 8),
            1 => valtr(&mut rng, 3 + round % 30, 1000),
            2 => star(&mut rng, 5 + round % 25, 6.0),
            _ => histogram(&mut rng, 2 + round % 10, 6),
        };
        let Some(p) = p else { continue };
        merges += check_extended(&p, &Ref::new(&p));
    }
    assert!(
        merges > 0,
        "no exact duplicates met: the merge path is untested"
    );
}

#[test]
fn tv4_integer_hexagon_by_hand() {
    // corner-cut triangle (0,0), (120,0), (40,100) scaled by 20 of TV4; every angle is
    // obtuse and every exit lies strictly inside an edge: 12 inserted points, 3n in all
    let p = Polygon::new(&[
        [12.0, 0.0],
        [102.0, 0.0],
        [108.0, 15.0],
        [48.0, 90.0],
        [36.0, 90.0],
        [4.0, 10.0],
    ])
    .unwrap();
    let e = normal_exits(&p);
    // (edge of the exit, exact point) for (exit_left, exit_right) of each edge; computed by
    // hand (line intersections) and checked with Python fractions
    let f = |a: f64, b: f64| a / b;
    let want: [[(usize, [f64; 2]); 2]; 6] = [
        [(4, [12.0, 30.0]), (2, [102.0, 22.5])],
        [
            (4, [f(408.0, 29.0), f(1020.0, 29.0)]),
            (4, [f(582.0, 29.0), f(1455.0, 29.0)]),
        ],
        [(0, [89.25, 0.0]), (4, [f(516.0, 17.0), f(1290.0, 17.0)])],
        [(0, [48.0, 0.0]), (0, [36.0, 0.0])],
        [(2, [f(912.0, 17.0), f(1410.0, 17.0)]), (0, [29.0, 0.0])],
        [
            (2, [f(2864.0, 41.0), f(2570.0, 41.0)]),
            (2, [f(3192.0, 41.0), f(2160.0, 41.0)]),
        ],
    ];
    for (i, (l, r)) in e.iter().enumerate() {
        for (got, (edge, pt)) in [(l, want[i][0]), (r, want[i][1])] {
            assert_eq!(got.at_vertex, None);
            assert_eq!(got.edge, edge, "edge {i}");
            assert!(
                (got.point - Point::new(pt[0], pt[1])).norm() < 1e-12,
                "edge {i}"
            );
        }
    }
    // the normals of e_0 rise to the cuts' neighbours: 30 at x = 12, 22.5 at x = 102
    assert_eq!((e[0].0.distance, e[0].1.distance), (30.0, 22.5));
    // edge 3 (top cut) throws a 12-wide, 90-high rectangle onto the bottom
    assert_eq!((e[3].0.distance, e[3].1.distance), (90.0, 90.0));
    let s = edge_shadows(&p);
    assert_eq!(
        s[3].vertices,
        vec![
            Point::new(48.0, 90.0),
            Point::new(36.0, 90.0),
            Point::new(36.0, 0.0),
            Point::new(48.0, 0.0)
        ]
    );
    let x = extended_shadow_polygon(&p);
    assert_eq!(x.vertices.len(), 18);
    // e_0 gets x = 29, 36, 48, 89.25 in this order
    for (q, want) in x.vertices[1..5].iter().zip([29.0, 36.0, 48.0, 89.25]) {
        assert!((q.x - want).abs() < 1e-12 && q.y == 0.0, "{q:?}");
    }
    assert!(x.flagged.iter().all(|&b| !b));
    check_extended(&p, &Ref::new(&p));
}

#[test]
fn spec5_quadrilateral_normal_hits_a_vertex_exactly() {
    let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 3.0]]).unwrap();
    let e = normal_exits(&p);
    // e_0's normal at (1, 0) is x = 1: it meets (1, 3) = v_3 exactly
    assert_eq!(e[0].1.at_vertex, Some(3));
    assert_eq!(e[0].1.edge, 3);
    // e_2's normal at (2, 1) runs down x = 2y into v_0 = (0, 0) exactly
    assert_eq!(e[2].0.at_vertex, Some(0));
    let x = extended_shadow_polygon(&p);
    // only the two exits of e_1 are inserted (both on e_3): (0.75, 2.25), (0.25, 0.75)
    assert_eq!(x.vertices.len(), 6);
    assert_eq!(x.vertices[4], Point::new(0.75, 2.25));
    assert_eq!(x.vertices[5], Point::new(0.25, 0.75));
    assert_eq!(x.parent_edge, vec![0, 1, 2, 3, 3, 3]);
    check_all_exits(&p, "spec5");
    check_extended(&p, &Ref::new(&p));
}

#[test]
fn distinct_exits_rounding_to_the_same_float_are_kept_and_flagged() {
    // two parallel bottom edges of direction (3, -1)-ish whose normals start 1e-20 apart and
    // meet the top edge y = 4 near x = 4/3, closer than an ulp
    let dl = 1e-20;
    let p = Polygon::new(&[
        [-6.0, 1.0],
        [-3.0, 1.0],
        [0.0, 0.0],
        [dl, 0.0],
        [3.0 + dl, -1.0],
        [6.0, -1.0],
        [6.0, 4.0],
        [-6.0, 4.0],
    ])
    .unwrap();
    let x = extended_shadow_polygon(&p);
    let r = Ref::new(&p);
    check_extended(&p, &r);
    let top: Vec<usize> = (0..x.vertices.len())
        .filter(|&k| x.inserted[k] && x.parent_edge[k] == 6)
        .collect();
    let flagged: Vec<usize> = top.iter().cloned().filter(|&k| x.flagged[k]).collect();
    assert_eq!(flagged.len(), 2, "{:?}", x);
    let (a, b) = (flagged[0], flagged[1]);
    assert_eq!(b, a + 1);
    assert_eq!(x.vertices[a], x.vertices[b]);
    // exactly distinct (reference), and the stored value is the correctly rounded one
    let e1 = r.normal_exit(1, true); // normal of e_1 at (0, 0)
    let e3 = r.normal_exit(3, false); // normal of e_3 at (dl, 0)
    assert_ne!(e1.point, e3.point);
    assert_eq!(to_pt(&e1.point), x.vertices[a]);
    assert_eq!(to_pt(&e3.point), x.vertices[a]);
    // no other vertex is flagged
    assert_eq!(x.flagged.iter().filter(|&&f| f).count(), 2);
}

#[test]
fn power_of_two_scalings_keep_every_decision() {
    let mut rng = Rng(6);
    for round in 0..20 {
        let p = if round % 2 == 0 {
            valtr(&mut rng, 5 + round, 50)
        } else {
            star(&mut rng, 6 + round, 20.0)
        };
        let Some(p) = p else { continue };
        let base = normal_exits(&p);
        let bx = extended_shadow_polygon(&p);
        for k in [-1000i32, -480, 480, 990] {
            let s = 2f64.powi(k / 2) * 2f64.powi(k - k / 2);
            let c: Vec<[f64; 2]> = p
                .vertices_array()
                .iter()
                .map(|v| [v[0] * s, v[1] * s])
                .collect();
            // Polygon validation near 1e-300 / 1e300 is not this module's business (its
            // orient2d under/overflows there); test every scale it accepts
            let Ok(ps) = Polygon::new(&c) else {
                assert!(k.abs() > 600, "scale 2^{k} rejected");
                continue;
            };
            let e = normal_exits(&ps);
            for (a, b) in base.iter().zip(&e) {
                for (x, y) in [(&a.0, &b.0), (&a.1, &b.1)] {
                    assert_eq!((x.edge, x.at_vertex), (y.edge, y.at_vertex), "scale 2^{k}");
                    let d = ((x.point.x * s - y.point.x).abs() + (x.point.y * s - y.point.y).abs())
                        / (s * scale_of(&p));
                    assert!(d < 1e-12, "scale 2^{k}: {:?} {:?}", x.point, y.point);
                    assert!((x.distance * s - y.distance).abs() <= 1e-12 * s * scale_of(&p));
                }
            }
            let xs = extended_shadow_polygon(&ps);
            assert_eq!(xs.parent_edge, bx.parent_edge, "scale 2^{k}");
            assert_eq!(xs.inserted, bx.inserted);
            assert_eq!(xs.flagged, bx.flagged);
        }
    }
}

// ---------------------------------------------------------------------------------------
// the adversarial convex families (SPEC 4, 5): exits do not advance monotonically

/// A long bottom edge under a flat arc of `m` tiny edges.
fn arc_over_long_edge(m: usize) -> Polygon {
    let mut pts = vec![[-1.0, 0.0], [1.0, 0.0]];
    // arc of a circle through (+-1, 0) with its centre far below: flat, tiny edges
    let c = -3.0;
    let r = (1.0f64 + c * c).sqrt();
    let a0 = (-c / r).acos(); // angle of (1, 0) from the centre, measured from the y axis
    for k in 1..m {
        let a = a0 - 2.0 * a0 * (k as f64) / (m as f64);
        pts.push([r * a.sin(), c + r * a.cos()]);
    }
    let p = Polygon::new(&pts).unwrap();
    assert!(p.is_convex());
    p
}

/// The pizza slice of SPEC 5: a crust of `k` long edges on a circle of radius 1000 about the
/// origin, the sides, and a rounded tip of `m` tiny edges at the crust's centre of curvature.
fn make_pizza_slice(k: usize, m: usize) -> Polygon {
    let half = std::f64::consts::PI / 6.0; // 60-degree slice opening along +x
    let big = 1000.0;
    let r = 1.0;
    let c = r / half.sin(); // tip circle centre (c, 0), tangent to both sides
    let mut pts = Vec::new();
    for j in 0..=k {
        let a = -half + 2.0 * half * (j as f64) / (k as f64);
        pts.push([big * a.cos(), big * a.sin()]);
    }
    // tip arc from angle pi/2 + half to 3pi/2 - half around (c, 0)
    let (t0, t1) = (
        std::f64::consts::FRAC_PI_2 + half,
        3.0 * std::f64::consts::FRAC_PI_2 - half,
    );
    for j in 0..=m {
        let a = t0 + (t1 - t0) * (j as f64) / (m as f64);
        pts.push([c + r * a.cos(), r * a.sin()]);
    }
    let p = Polygon::with_options(
        &pts,
        PolygonOptions {
            merge_collinear: true,
        },
    )
    .unwrap();
    assert!(p.is_convex());
    p
}

fn check_family(p: &Polygon, sample: usize, rng: &mut Rng) {
    let sweep = normal_exits_with(p, ExitMethod::Sweep).unwrap();
    assert_eq!(
        sweep,
        normal_exits_with(p, ExitMethod::BinarySearch).unwrap()
    );
    if p.n() <= 30_000 {
        assert_eq!(sweep, normal_exits_with(p, ExitMethod::Bvh).unwrap());
    }
    let x = extended_shadow_polygon(p);
    assert!(x.vertices.len() <= 3 * p.n());
    // a few exits against the exact reference
    let r = Ref::new(p);
    for _ in 0..sample {
        let i = rng.below(p.n() as u64) as usize;
        check_exit(p, &r, i, false, &sweep[i].0, "family");
        check_exit(p, &r, i, true, &sweep[i].1, "family");
    }
}

#[test]
fn arc_over_a_long_edge_family() {
    let mut rng = Rng(7);
    for m in [10, 1000, 20_000, 100_000] {
        let p = arc_over_long_edge(m);
        check_family(&p, if m <= 1000 { 10 } else { 1 }, &mut rng);
        // the arc meets the long edge at acute angles: its normals leave at once, and its
        // shadow is the whole polygon
        let e = normal_exit(&p, 0, false);
        assert_eq!((e.at_vertex, e.distance), (Some(0), 0.0));
        let s = fingertrack_core::shadow::edge_shadow(&p, 0);
        assert_eq!(s.vertices, p.vertices().to_vec());
    }
}

#[test]
fn pizza_slice_family() {
    let mut rng = Rng(8);
    for (k, m) in [(6, 10), (20, 1000), (40, 20_000), (100, 100_000)] {
        let p = make_pizza_slice(k, m);
        check_family(&p, if m <= 1000 { 10 } else { 1 }, &mut rng);
        // every crust edge's shadow holds the whole tip
        let s = fingertrack_core::shadow::edge_shadow(&p, k / 2);
        assert!(s.vertices.len() > m, "{}", s.vertices.len());
    }
}
