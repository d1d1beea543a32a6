//! Robust cycles against an independent oracle: a plain f64 re-simulation of every walk
//! from the definitions (apexes by line intersection, the lap map by free rotation, every
//! foot on its closed edge at the ends of each step and where the rotating ray is parallel
//! to the tracker edge, the normals' positive span), sharing no code with the library; and
//! the search against brute-force enumeration of edge sequences.
#![allow(clippy::needless_range_loop)]

use fingertrack_core::cycle::{
    check_walk, find_robust_cycle, find_robust_cycles, search_cycles, LapMap, SearchOptions,
    WalkCheck, WalkFailure,
};
use fingertrack_core::grip::Direction;
use fingertrack_core::random::{random_convex_polygon, SplitMix64};
use fingertrack_core::Polygon;
use std::f64::consts::PI;

type P2 = [f64; 2];

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}
fn add(a: P2, b: P2) -> P2 {
    [a[0] + b[0], a[1] + b[1]]
}
fn mul(a: P2, s: f64) -> P2 {
    [a[0] * s, a[1] * s]
}
fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn norm(a: P2) -> f64 {
    a[0].hypot(a[1])
}
fn unit(a: P2) -> P2 {
    mul(a, 1.0 / norm(a))
}
fn rot(a: P2, t: f64) -> P2 {
    let (s, c) = t.sin_cos();
    [c * a[0] - s * a[1], s * a[0] + c * a[1]]
}

/// The independent model of a polygon's walks.
struct Oracle {
    v: Vec<P2>,
    diam: f64,
}

struct Sim {
    /// Smallest margin over every condition (length units; negative: violated).
    margin: f64,
    rotation: f64,
    /// `|rho after one lap - rho_0|`.
    closure: f64,
    sense: f64,
    grips: Vec<P2>,
    landings: Vec<f64>,
}

impl Oracle {
    fn new(p: &Polygon) -> Self {
        let v = p.vertices_array();
        let mut diam = 0.0f64;
        for a in &v {
            for b in &v {
                diam = diam.max(norm(sub(*a, *b)));
            }
        }
        Oracle { v, diam }
    }
    fn seg(&self, e: usize) -> (P2, P2) {
        let n = self.v.len();
        (self.v[e % n], self.v[(e + 1) % n])
    }
    fn apex(&self, a: usize, b: usize) -> Option<P2> {
        let (p, p1) = self.seg(a);
        let (q, q1) = self.seg(b);
        let (u, w) = (sub(p1, p), sub(q1, q));
        let d = cross(u, w);
        if d == 0.0 {
            return None;
        }
        Some(add(p, mul(u, cross(sub(q, p), w) / d)))
    }
    /// Unit direction from the apex along line `e` toward the edge (its ray in the wedge).
    fn ray(&self, apex: P2, e: usize) -> P2 {
        let (a, b) = self.seg(e);
        let t = unit(sub(b, a));
        let mid = mul(add(a, b), 0.5);
        if dot(sub(mid, apex), t) >= 0.0 {
            t
        } else {
            mul(t, -1.0)
        }
    }
    /// Signed margin of the foot of `g` on edge `e` (length units).
    fn foot_margin(&self, g: P2, e: usize) -> f64 {
        let (a, b) = self.seg(e);
        let d = sub(b, a);
        let l = norm(d);
        let t = dot(sub(g, a), d) / (l * l);
        t.min(1.0 - t) * l
    }
    /// The free lap map on `rho_0` (signed apex distance on the ray of `E_0` about `V_0`):
    /// `rho_0 -> slope rho_0 + offset`.
    fn lap_map(&self, edges: &[usize]) -> Option<(f64, f64)> {
        let m = edges.len();
        let image = |r0: f64| -> Option<f64> {
            let mut r = r0;
            for k in 0..m {
                let (ek, ek1, ek2) = (edges[k], edges[(k + 1) % m], edges[(k + 2) % m]);
                let v = self.apex(ek, ek1)?;
                let u_to = self.ray(v, ek1);
                let g = add(v, mul(u_to, r)); // landing point on line E_{k+1}
                let v2 = self.apex(ek1, ek2)?;
                let u2 = self.ray(v2, ek1);
                r = dot(sub(g, v2), u2);
            }
            Some(r)
        };
        let a = image(0.0)?;
        let b = image(1.0)?;
        Some((b - a, a))
    }
    /// Simulates the walk from `rho_0` with every condition as a margin.
    fn simulate(&self, edges: &[usize], rho0: f64) -> Option<Sim> {
        let m = edges.len();
        let mut margin = f64::INFINITY;
        let mut rotation = 0.0;
        let mut sense = 0.0;
        let mut rho = rho0;
        let mut grips = Vec::new();
        let mut rhos = Vec::new();
        for k in 0..m {
            let (a, b, c) = (edges[k], edges[(k + 1) % m], edges[(k + 2) % m]);
            let v = self.apex(a, b)?;
            let ua = self.ray(v, a);
            let ub = self.ray(v, b);
            let theta = cross(ua, ub).abs().atan2(dot(ua, ub));
            let s = cross(ua, ub).signum();
            if k == 0 {
                sense = s;
            } else if s != sense {
                return None;
            }
            if theta >= PI / 2.0 {
                return None;
            }
            margin = margin.min(rho);
            let g0 = add(v, mul(ua, rho));
            grips.push(g0);
            rhos.push(rho);
            // sample angles: the ends, the parallel directions, and a grid
            let mut angles: Vec<f64> = (0..=64).map(|q| theta * q as f64 / 64.0).collect();
            let (c0, c1) = self.seg(c);
            let tc = unit(sub(c1, c0));
            for dir in [tc, mul(tc, -1.0)] {
                let ang = s * cross(ua, dir).atan2(dot(ua, dir));
                if ang > 0.0 && ang < theta {
                    angles.push(ang);
                }
            }
            for &t in &angles {
                let g = add(v, rot(mul(ua, rho), s * t));
                for e in [a, b, c] {
                    margin = margin.min(self.foot_margin(g, e));
                }
            }
            // normals positively span
            let n = |e: usize| {
                let (p0, p1) = self.seg(e);
                let d = sub(p1, p0);
                [-d[1], d[0]]
            };
            let dets = [cross(n(a), n(b)), cross(n(b), n(c)), cross(n(c), n(a))];
            if !(dets.iter().all(|&x| x > 0.0) || dets.iter().all(|&x| x < 0.0)) {
                margin = f64::NEG_INFINITY;
            }
            rotation += theta;
            let g1 = add(v, mul(ub, rho));
            let v2 = self.apex(b, c)?;
            rho = dot(sub(g1, v2), self.ray(v2, b));
        }
        let landings = (0..m).map(|k| rhos[(k + m - 1) % m]).collect();
        Some(Sim {
            margin,
            rotation,
            closure: (rho - rho0).abs(),
            sense,
            grips,
            landings,
        })
    }
    /// The oracle's verdict: `Some(margin)` of the best periodic start (reflection: its
    /// fixed point; translation with zero drift: the best of a scan), `None` if undefined.
    fn best_margin(&self, edges: &[usize]) -> Option<f64> {
        let (slope, offset) = self.lap_map(edges)?;
        if slope < 0.0 {
            let x = offset / (1.0 - slope);
            Some(self.simulate(edges, x)?.margin)
        } else if offset.abs() > 1e-9 * self.diam {
            Some(-offset.abs()) // drift
        } else {
            let mut best = f64::NEG_INFINITY;
            for q in 1..400 {
                let r = self.diam * 4.0 * q as f64 / 400.0;
                if let Some(s) = self.simulate(edges, r) {
                    best = best.max(s.margin);
                }
            }
            Some(best)
        }
    }
}

/// Checks a certificate against the oracle; returns the oracle's margin.
fn verify_certificate(p: &Polygon, c: &fingertrack_core::cycle::RobustCycle) -> f64 {
    let o = Oracle::new(p);
    let sim = o
        .simulate(&c.edges, c.apex_distances[0])
        .expect("simulation of a certified cycle");
    let tol = 1e-9 * o.diam;
    assert!(
        sim.margin >= -tol,
        "{:?}: oracle margin {}",
        c.edges,
        sim.margin
    );
    assert!(sim.closure <= tol, "{:?}: the lap does not close", c.edges);
    assert!((sim.rotation - c.rotation_per_lap).abs() < 1e-9);
    let want_sense = if c.direction == Direction::Ccw {
        1.0
    } else {
        -1.0
    };
    assert_eq!(sim.sense, want_sense);
    for k in 0..c.len() {
        let g = [c.grip_centres[k].x, c.grip_centres[k].y];
        assert!(norm(sub(g, sim.grips[k])) <= tol, "grip {k}");
        assert!((sim.landings[k] - c.landing_distances[k]).abs() <= tol);
    }
    // the certificate's slack is its smallest margin: the oracle's margin is not larger
    // than it by more than the sampling error, and not smaller (it samples the extremes)
    assert!(c.slack.min_margin >= -tol);
    assert!(
        sim.margin <= c.slack.min_margin + tol,
        "{} vs {}",
        sim.margin,
        c.slack.min_margin
    );
    assert!((c.slack.value - c.slack.min_margin / p.diameter()).abs() <= 1e-12);
    // rotation per lap: m pi - 2 pi w for some integer w
    let w = (c.len() as f64 * PI - c.rotation_per_lap) / (2.0 * PI);
    if p.is_convex() {
        assert!((w - w.round()).abs() < 1e-9, "w = {w}");
    }
    sim.margin
}

fn star(r: &mut SplitMix64, n: usize, scale: u64) -> Vec<P2> {
    let mut angs: Vec<f64> = (0..n)
        .map(|_| r.below(1 << 20) as f64 / (1u64 << 20) as f64 * std::f64::consts::TAU)
        .collect();
    angs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    angs.iter()
        .map(|&t| {
            let rad = (scale / 2 + r.below(scale)) as f64;
            [(rad * t.cos()).round(), (rad * t.sin()).round()]
        })
        .collect()
}

/// All closed walks over strict pairs with the smallest edge first and canonical rotation,
/// up to `maxlen` (brute force, no step graph).
fn all_walks(p: &Polygon, maxlen: usize) -> Vec<Vec<usize>> {
    fn rec(p: &Polygon, maxlen: usize, seq: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        let m = seq.len();
        if m >= 3 && fingertrack_core::wedge::strict_pairable(p, seq[m - 1], seq[0]) {
            let canonical = (1..m).all(|r| {
                let rot: Vec<usize> = seq[r..].iter().chain(seq[..r].iter()).cloned().collect();
                rot >= *seq
            });
            if canonical {
                out.push(seq.clone());
            }
        }
        if m == maxlen {
            return;
        }
        for e in seq[0]..p.n() {
            if e != seq[m - 1] && fingertrack_core::wedge::strict_pairable(p, seq[m - 1], e) {
                seq.push(e);
                rec(p, maxlen, seq, out);
                seq.pop();
            }
        }
    }
    let mut out = Vec::new();
    for s in 0..p.n() {
        rec(p, maxlen, &mut vec![s], &mut out);
    }
    out.sort();
    out
}

#[test]
fn check_walk_agrees_with_the_oracle_on_random_polygons() {
    let mut r = SplitMix64::new(2024);
    let (mut feasible, mut infeasible, mut compared) = (0, 0, 0);
    for _ in 0..700 {
        let n = 3 + r.below(6) as usize;
        let v = star(&mut r, n, 60);
        let Ok(p) = Polygon::new(&v) else { continue };
        let o = Oracle::new(&p);
        let tol = 1e-9 * o.diam;
        for w in all_walks(&p, 6) {
            let res = check_walk(&p, &w).unwrap();
            match &res {
                WalkCheck::Feasible(c) => {
                    feasible += 1;
                    verify_certificate(&p, c);
                }
                WalkCheck::Infeasible(f) => {
                    infeasible += 1;
                    assert_ne!(*f, WalkFailure::Unknown);
                    if matches!(
                        f,
                        WalkFailure::MixedSense { .. } | WalkFailure::Backtrack { .. }
                    ) {
                        continue;
                    }
                    if let Some(m) = o.best_margin(&w) {
                        compared += 1;
                        assert!(m <= tol, "{v:?} {w:?}: {f:?} but oracle margin {m}");
                    }
                }
            }
        }
    }
    assert!(
        feasible > 50 && infeasible > 500 && compared > 200,
        "{feasible} {infeasible} {compared}"
    );
}

#[test]
fn search_equals_brute_force_enumeration() {
    let mut r = SplitMix64::new(99);
    let mut with_cycles = 0;
    for _ in 0..800 {
        let n = 3 + r.below(6) as usize;
        let v = star(&mut r, n, 50);
        let Ok(p) = Polygon::new(&v) else { continue };
        let opts = SearchOptions {
            max_length: 6,
            prune_convex_lengths: false,
            ..SearchOptions::default()
        };
        let s = search_cycles(&p, &opts).unwrap();
        assert!(s.complete());
        let mut got: Vec<Vec<usize>> = s.cycles.iter().map(|c| c.edges.clone()).collect();
        got.sort();
        // every feasible closed walk, powers of shorter walks included (SPEC 6: once per
        // edge sequence up to rotation)
        let want: Vec<Vec<usize>> = all_walks(&p, 6)
            .into_iter()
            .filter(|w| check_walk(&p, w).unwrap().is_feasible())
            .collect();
        assert_eq!(got, want, "{v:?}");
        with_cycles += usize::from(!got.is_empty());
        // the SPEC order: length, then decreasing slack, ccw before cw
        for pair in s.cycles.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            assert!(a.len() <= b.len());
            if a.len() == b.len() {
                assert!(a.slack.min_margin >= b.slack.min_margin - 1e-9 * p.diameter());
            }
        }
    }
    assert!(with_cycles > 30, "{with_cycles}");
}

#[test]
fn every_reported_cycle_passes_the_oracle() {
    let mut r = SplitMix64::new(7);
    let mut seen = [0usize; 10];
    for case in 0..1200 {
        let n = 4 + r.below(10) as usize;
        let v = if case % 3 == 0 {
            match random_convex_polygon(n, case) {
                Ok(v) => v,
                Err(_) => continue,
            }
        } else {
            star(&mut r, n, 2000)
        };
        let Ok(p) = Polygon::new(&v) else { continue };
        for c in find_robust_cycles(&p, 9).unwrap() {
            verify_certificate(&p, &c);
            seen[c.len()] += 1;
        }
    }
    assert!(seen[3] > 50, "{seen:?}");
}

#[test]
fn acute_triangles_rotate_at_the_incircle_touch_points_obtuse_and_right_never() {
    let mut r = SplitMix64::new(11);
    let (mut acute, mut other) = (0, 0);
    for _ in 0..3000 {
        let pts: Vec<[i64; 2]> = (0..3)
            .map(|_| [r.below(41) as i64 - 20, r.below(41) as i64 - 20])
            .collect();
        let v: Vec<P2> = pts.iter().map(|q| [q[0] as f64, q[1] as f64]).collect();
        let Ok(p) = Polygon::new(&v) else { continue };
        let w = p.vertices_array();
        let iv: Vec<[i64; 2]> = w.iter().map(|q| [q[0] as i64, q[1] as i64]).collect();
        // exact on integers: vertex k is acute iff the dot product of its edges is positive
        let dot_at = |k: usize| {
            let (a, b, c) = (iv[k], iv[(k + 1) % 3], iv[(k + 2) % 3]);
            (b[0] - a[0]) * (c[0] - a[0]) + (b[1] - a[1]) * (c[1] - a[1])
        };
        let is_acute = (0..3).all(|k| dot_at(k) > 0);
        let cycles = find_robust_cycles(&p, 9).unwrap();
        if !is_acute {
            other += 1;
            assert!(cycles.is_empty(), "{v:?}");
            assert!(find_robust_cycle(&p, 9).unwrap().is_none());
            continue;
        }
        acute += 1;
        // the two 3-cycles, then their powers (run twice, three times) as walks of their own
        assert_eq!(cycles.len(), 6, "{v:?}");
        for (k, c) in cycles.iter().enumerate().skip(2) {
            let root = &cycles[k % 2].edges;
            assert_eq!(c.edges, root.repeat(k / 2 + 1), "{v:?}");
            assert_eq!(c.direction, cycles[k % 2].direction);
        }
        let (a, b, c) = (w[0], w[1], w[2]);
        let (la, lb, lc) = (norm(sub(b, c)), norm(sub(c, a)), norm(sub(a, b)));
        let s = 0.5 * (la + lb + lc);
        // touch points on AB (edge 0), BC (edge 1), CA (edge 2)
        let touch = [
            add(a, mul(unit(sub(b, a)), s - la)),
            add(b, mul(unit(sub(c, b)), s - lb)),
            add(c, mul(unit(sub(a, c)), s - lc)),
        ];
        let ccw = &cycles[0];
        assert_eq!(
            (ccw.edges.clone(), ccw.direction),
            (vec![0, 2, 1], Direction::Ccw)
        );
        assert_eq!(
            (cycles[1].edges.clone(), cycles[1].direction),
            (vec![0, 1, 2], Direction::Cw)
        );
        for cyc in &cycles {
            // a 3-cycle turns by pi; its power run r times by r pi (identity lap for r = 2)
            let r = cyc.len() / 3;
            assert!((cyc.rotation_per_lap - r as f64 * PI).abs() < 1e-12);
            let lap = if r == 2 {
                LapMap::Identity
            } else {
                LapMap::Reflection
            };
            assert_eq!(cyc.lap, lap);
            for (k, &e) in cyc.edges.iter().enumerate() {
                let g = [cyc.grip_centres[k].x, cyc.grip_centres[k].y];
                assert!(norm(sub(g, touch[e])) < 1e-9 * (1.0 + s), "{v:?} {e}");
            }
            verify_certificate(&p, cyc);
            if r == 1 {
                // 3 fingers: the released finger (on E_k) is the next tracker, on its edge
                assert_eq!(cyc.fingers, 3);
                for st in &cyc.schedule {
                    assert_eq!(st.place.finger, st.release);
                    assert_eq!(st.place.edge, st.fixed[0].edge);
                }
            }
        }
    }
    assert!(acute > 300 && other > 300, "{acute} {other}");
}

/// A triangle with its three corners cut: the hexagon `(1-f) A + f B`, ... (TV4 family).
fn corner_cut(a: P2, b: P2, c: P2, f: [f64; 3]) -> Vec<P2> {
    let lerp = |p: P2, q: P2, t: f64| add(mul(p, 1.0 - t), mul(q, t));
    vec![
        lerp(a, b, f[0]),
        lerp(b, a, f[1]),
        lerp(b, c, f[1]),
        lerp(c, b, f[2]),
        lerp(c, a, f[2]),
        lerp(a, c, f[0]),
    ]
}

#[test]
fn corner_cut_triangles_follow_the_interval_criterion() {
    // The long edges 0, 2, 4 lie on the triangle's sides; its 3-cycle exists iff the
    // incircle tangent lengths lie in the three intervals (FINDINGS 8); "all x > 0" always
    // holds, so the paper's criterion would accept every one of them.
    let mut r = SplitMix64::new(3);
    let (mut yes, mut no) = (0, 0);
    for _ in 0..600 {
        let a = [0.0, 0.0];
        let b = [(200 + r.below(200)) as f64, 0.0];
        let c = [(r.below(300)) as f64 - 50.0, (150 + r.below(250)) as f64];
        let f = [
            (1 + r.below(40)) as f64 / 100.0,
            (1 + r.below(40)) as f64 / 100.0,
            (1 + r.below(40)) as f64 / 100.0,
        ];
        let v: Vec<P2> = corner_cut(a, b, c, f)
            .into_iter()
            .map(|q| [q[0].round(), q[1].round()])
            .collect();
        let Ok(p) = Polygon::new(&v) else { continue };
        if p.n() != 6 || !p.is_convex() {
            continue;
        }
        let o = Oracle::new(&p);
        let walk = [0usize, 4, 2];
        let Some(m) = o.best_margin(&walk) else {
            continue;
        };
        let res = check_walk(&p, &walk).unwrap();
        // the landing distances of a 3-cycle are positive whenever the apexes bound a
        // triangle: x* are its tangent lengths
        if m > 1e-6 * o.diam {
            assert!(res.is_feasible(), "{v:?}");
            yes += 1;
        } else if m < -1e-6 * o.diam {
            assert!(!res.is_feasible(), "{v:?}");
            no += 1;
        }
    }
    assert!(yes > 50 && no > 50, "{yes} {no}");
}

#[test]
fn convex_polygons_never_have_cycles_of_length_4_or_5() {
    let mut r = SplitMix64::new(5);
    let mut total = 0;
    for case in 0..1500u64 {
        let n = 4 + r.below(9) as usize;
        let v = match case % 3 {
            0 => random_convex_polygon(n, case).unwrap(),
            1 => {
                let a = [0.0, 0.0];
                let b = [(200 + r.below(200)) as f64, 0.0];
                let c = [(r.below(300)) as f64 - 50.0, (150 + r.below(250)) as f64];
                let f = [0.05, 0.1 + r.below(20) as f64 / 100.0, 0.15];
                corner_cut(a, b, c, f)
                    .into_iter()
                    .map(|q| [q[0].round(), q[1].round()])
                    .collect()
            }
            _ => {
                // near-regular polygons (many strict pairs)
                let rad = 1000.0;
                (0..n)
                    .map(|k| {
                        let t = std::f64::consts::TAU
                            * (k as f64 + 0.2 * (r.below(100) as f64 / 100.0))
                            / n as f64;
                        [(rad * t.cos()).round(), (rad * t.sin()).round()]
                    })
                    .collect()
            }
        };
        let Ok(p) = Polygon::new(&v) else { continue };
        if !p.is_convex() {
            continue;
        }
        let s = search_cycles(
            &p,
            &SearchOptions {
                max_length: 6,
                prune_convex_lengths: false,
                ..SearchOptions::default()
            },
        )
        .unwrap();
        assert!(s.complete());
        for c in &s.cycles {
            assert!(c.len() != 4 && c.len() != 5, "{v:?} {:?}", c.edges);
            total += 1;
        }
    }
    assert!(total > 20, "{total}");
}

/// FINDINGS 8's practical criterion for convex polygons, computed independently: three edge
/// lines bound an acute triangle containing the polygon, and its incircle touch points lie
/// in the three intervals (the landing conditions of the three steps).
fn three_cycles_by_criterion(p: &Polygon) -> Option<Vec<Vec<usize>>> {
    let o = Oracle::new(p);
    let n = p.n();
    let tol = 1e-7 * o.diam;
    let mut out = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            for c in b + 1..n {
                let (Some(vab), Some(vbc), Some(vca)) = (o.apex(a, b), o.apex(b, c), o.apex(c, a))
                else {
                    continue;
                };
                // the triangle T of the three lines contains the polygon: every vertex on
                // the inner side of each line (the polygon's inner side)
                let mut contains = true;
                let mut tight = false;
                for &e in &[a, b, c] {
                    let (p0, p1) = o.seg(e);
                    for q in &o.v {
                        let s = cross(sub(p1, p0), sub(*q, p0)) / norm(sub(p1, p0));
                        if s < -tol {
                            contains = false;
                        } else if s.abs() <= tol && s != 0.0 {
                            tight = true;
                        }
                    }
                }
                // T must be a proper triangle with the polygon inside: its vertices are the
                // apexes; acute at each
                let ang = |x: P2, y: P2, z: P2| {
                    let (u, w) = (sub(y, x), sub(z, x));
                    cross(u, w).abs().atan2(dot(u, w))
                };
                let area = cross(sub(vbc, vab), sub(vca, vab));
                if !contains || area.abs() < tol * tol || tight {
                    continue;
                }
                let angles = [ang(vab, vbc, vca), ang(vbc, vca, vab), ang(vca, vab, vbc)];
                if angles.iter().any(|&t| (t - PI / 2.0).abs() < 1e-9) {
                    return None; // too close to call in f64
                }
                if angles.iter().any(|&t| t > PI / 2.0) {
                    continue;
                }
                // incircle touch point on each line; the landing condition: its distance
                // from the step's apex in [max(a)/cos, min(b)], i.e. the touch point's
                // perpendicular feet on both lines inside both edges
                let la = norm(sub(vbc, vca));
                let lb = norm(sub(vca, vab));
                let lc = norm(sub(vab, vbc));
                let s = 0.5 * (la + lb + lc);
                // tangent length at each apex of T
                let tl = |x: P2| {
                    if x == vab {
                        s - la
                    } else if x == vbc {
                        s - lb
                    } else {
                        s - lc
                    }
                };
                let mut ok = true;
                let mut close = false;
                for (x, y, apex) in [(a, b, vab), (b, c, vbc), (c, a, vca)] {
                    // the touch points on lines x and y at distance tl(apex) from the apex
                    let r = tl(apex);
                    let ux = o.ray(apex, x);
                    let uy = o.ray(apex, y);
                    for g in [add(apex, mul(ux, r)), add(apex, mul(uy, r))] {
                        for e in [x, y] {
                            let m = o.foot_margin(g, e);
                            if m < -tol {
                                ok = false;
                            }
                            if m.abs() <= tol {
                                close = true;
                            }
                        }
                    }
                }
                if close {
                    return None;
                }
                if ok {
                    out.push(vec![a, b, c]);
                }
            }
        }
    }
    Some(out)
}

#[test]
fn convex_three_cycles_are_exactly_the_acute_including_triangles() {
    let mut r = SplitMix64::new(31);
    let mut found = 0;
    let mut checked = 0;
    for case in 0..1200u64 {
        let n = 4 + r.below(7) as usize;
        let v: Vec<P2> = if case % 2 == 0 {
            random_convex_polygon(n, case).unwrap()
        } else {
            let a = [0.0, 0.0];
            let b = [(200 + r.below(200)) as f64, 0.0];
            let c = [(r.below(300)) as f64 - 50.0, (150 + r.below(250)) as f64];
            let f = [
                (1 + r.below(30)) as f64 / 100.0,
                (1 + r.below(30)) as f64 / 100.0,
                (1 + r.below(30)) as f64 / 100.0,
            ];
            corner_cut(a, b, c, f)
                .into_iter()
                .map(|q| [q[0].round(), q[1].round()])
                .collect()
        };
        let Ok(p) = Polygon::new(&v) else { continue };
        if !p.is_convex() {
            continue;
        }
        let Some(want) = three_cycles_by_criterion(&p) else {
            continue;
        };
        checked += 1;
        let mut got: Vec<Vec<usize>> = find_robust_cycles(&p, 3)
            .unwrap()
            .into_iter()
            .filter(|c| c.direction == Direction::Cw)
            .map(|c| {
                let mut e = c.edges.clone();
                e.sort();
                e
            })
            .collect();
        got.sort();
        assert_eq!(got, want, "{v:?}");
        found += want.len();
        // each 3-cycle turns by pi, its grip centres are the touch points of T
        for c in find_robust_cycles(&p, 3).unwrap() {
            assert!((c.rotation_per_lap - PI).abs() < 1e-9);
        }
    }
    assert!(checked > 800 && found > 100, "{checked} {found}");
}

#[test]
fn identity_laps_of_a_tangential_quadrilateral_are_one_parameter_families() {
    // Every edge touches the unit circle (vertices are exact rational tangent-line
    // intersections, scaled to integers): every 3-cycle has that incircle, so two 3-cycles
    // sharing a step have the same fixed point there and their composition is an
    // identity lap (alternating sum exactly 0), feasible on a whole range of starts.
    let v = [
        [157728.0, -2681376.0],
        [2168760.0, 0.0],
        [279840.0, 2518560.0],
        [-2520672.0, 130944.0],
    ];
    let p = Polygon::new(&v).unwrap();
    let o = Oracle::new(&p);
    let tol = 1e-9 * o.diam;
    let cycles = find_robust_cycles(&p, 9).unwrap();
    let families: Vec<_> = cycles
        .iter()
        .filter(|c| c.lap == LapMap::Identity)
        .collect();
    assert!(!families.is_empty());
    for c in &families {
        assert_eq!(c.len() % 2, 0);
        assert_eq!(c.fingers, 4);
        verify_certificate(&p, c);
        let (lo, hi) = c.free_range.unwrap();
        assert!(lo < hi);
        assert!((c.landing_distances[0] - 0.5 * (lo + hi)).abs() <= tol);
        // the free lap map is the identity
        let (slope, offset) = o.lap_map(&c.edges).unwrap();
        assert!(
            (slope - 1.0).abs() < 1e-6 && offset.abs() <= tol,
            "{slope} {offset}"
        );
        // x_0 -> rho_0 = l_0 - x_0 (convex: opposite sides of the apexes)
        let m = c.len();
        let (e0, e1, el) = (c.edges[0], c.edges[1], c.edges[m - 1]);
        let l0 = norm(sub(o.apex(el, e0).unwrap(), o.apex(e0, e1).unwrap()));
        for (x, inside) in [
            (lo, true),
            (hi, true),
            (0.5 * (lo + hi), true),
            (lo - 1e-6 * o.diam, false),
            (hi + 1e-6 * o.diam, false),
        ] {
            let sim = o.simulate(&c.edges, l0 - x).unwrap();
            assert!(sim.closure <= tol);
            if inside {
                assert!(sim.margin >= -tol, "{x}: {}", sim.margin);
            } else {
                assert!(sim.margin < 0.0, "{x}: {}", sim.margin);
            }
        }
    }
}
