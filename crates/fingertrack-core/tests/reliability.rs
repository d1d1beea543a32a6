//! Reliability (issue 6): junk f64 coordinates (NaN, inf, subnormals, 1e300, huge and tiny
//! scales) through `Polygon::new`, the pairing graph, the analysis and grips: every call
//! returns `Ok` or `Err`, never a panic, and no NaN in what it returns.

use fingertrack_core::analysis::{analyze, AnalysisOptions};
use fingertrack_core::geometry::Point;
use fingertrack_core::grip::{Direction, Grip};
use fingertrack_core::pairing::{pairing_graph, strict_pairs, PairingOptions};
use fingertrack_core::Polygon;
use proptest::prelude::*;

/// Nasty doubles: special values, subnormals, extremes, and small integers (so that some
/// inputs are valid polygons).
fn nasty() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => (-12i32..=12).prop_map(f64::from),
        1 => prop::sample::select(vec![
            0.0,
            -0.0,
            5e-324,
            -5e-324,
            2.2e-308,
            1e-300,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ]),
        1 => any::<f64>(),
    ]
}

fn scale() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![
        1.0,
        1.0,
        2f64.powi(-540),
        2f64.powi(900),
        1e-300,
        1e300,
        5e-324,
    ])
}

fn coords() -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop_oneof![
        prop::collection::vec([nasty(), nasty()], 0..9),
        (
            prop::collection::vec([-12i32..=12, -12i32..=12], 3..9),
            scale()
        )
            .prop_map(|(v, s)| {
                v.into_iter()
                    .map(|[x, y]| [f64::from(x) * s, f64::from(y) * s])
                    .collect()
            }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn junk_never_panics(v in coords(), t0 in 0.0f64..=1.0, t1 in 0.0f64..=1.0,
                         e in 0usize..9, f in 0usize..9, k in 0usize..9) {
        let Ok(p) = Polygon::new(&v) else { return Ok(()); };
        prop_assert!(p.n() >= 3);
        for q in p.vertices() {
            prop_assert!(q.x.is_finite() && q.y.is_finite());
        }
        if let Ok(pairs) = strict_pairs(&p) {
            for (i, j) in pairs {
                prop_assert!(i < p.n() && j < p.n() && i != j);
            }
        }
        let _ = pairing_graph(&p, &PairingOptions::default());
        let opts = AnalysisOptions { budget: Some(2000), ..AnalysisOptions::default() };
        let _ = analyze(&p, &opts);
        let n = p.n();
        let vs = p.vertices();
        let on = |i: usize, t: f64| {
            let (a, b) = (vs[i % n], vs[(i + 1) % n]);
            Point::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y))
        };
        if let Ok(g) = Grip::new(&p, [(e % n, on(e, t0)), (f % n, on(f, t1))], k % n) {
            let _ = g.limits();
            let _ = g.block_angle(Direction::Ccw);
            let _ = g.block_angle(Direction::Cw);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Bugs the fuzz targets (crates/fingertrack-fuzz, fuzz/) found, kept as regression tests.

use fingertrack_core::grip::GripOptions;
use fingertrack_core::pairing::{Method, Rule};
use num_rational::BigRational;
use num_traits::{FromPrimitive, Signed};
use std::sync::Arc;

fn q(x: f64) -> BigRational {
    BigRational::from_f64(x).unwrap()
}

/// A subnormal vertex: exactly, edges 1 and 2 of the canonical triangle meet at the acute
/// vertex (5e-324, 0) (the dot product of the two edge vectors leaving it is 2^-2148 > 0),
/// so (1, 2) is a strict pair. `pairing_graph` dropped it: its f64 `theta` was NaN (the
/// unit vector of the edge (5e-324, 0) by `normalize` is 0/0), and `theta >= min_theta`
/// fails for NaN.
#[test]
fn subnormal_vertex_keeps_its_strict_pair() {
    let p = Polygon::new(&[[0.0, 1.0], [5e-324, 0.0], [0.0, 0.0]]).unwrap();
    let v = p.vertices();
    // exact: at v_2 = (5e-324, 0) the edges to v_1 = (0, 0) and v_0 = (0, 1)
    let (ax, ay) = (q(v[1].x) - q(v[2].x), q(v[1].y) - q(v[2].y));
    let (bx, by) = (q(v[0].x) - q(v[2].x), q(v[0].y) - q(v[2].y));
    let dot = ax * bx + ay * by;
    assert!(dot.is_positive(), "the vertex is acute exactly");
    let g = pairing_graph(&p, &PairingOptions::default()).unwrap();
    let ids: Vec<(usize, usize)> = g.iter().map(|q| (q.i, q.j)).collect();
    assert_eq!(ids, vec![(0, 2), (1, 2)]);
    assert_eq!(ids, strict_pairs(&p).unwrap());
    for pair in &g {
        // exactly in (0, pi/2); the f64 FRAC_PI_2 is itself below pi/2
        let t = pair.theta.unwrap();
        assert!(t > 0.0 && t <= std::f64::consts::FRAC_PI_2, "{pair:?}");
        assert!(no_nan_pair(pair), "{pair:?}");
    }
    let a = analyze(&p, &AnalysisOptions::default()).unwrap();
    assert_eq!(a.n_pairs, 2);
}

fn no_nan_pair(p: &fingertrack_core::pairing::Pair) -> bool {
    let mut v = vec![];
    if let Some(a) = p.apex {
        v.extend([a.x, a.y]);
    }
    v.extend(p.theta);
    for r in [p.range_i, p.range_j, p.rho_interval, p.length_interval]
        .into_iter()
        .flatten()
    {
        v.extend([r.0, r.1]);
    }
    v.iter().all(|x| !x.is_nan())
}

/// Fuzz finding (pairing, 1224 runs): nearly parallel edges with an apex beyond f64
/// (`line_intersection` gave (NaN, -inf) and the ranges inf - inf = NaN), and a strict
/// pair whose f64 theta underflowed to 0 (then `length_interval = inf * sin 0 = NaN`).
/// Metric outputs may overflow to inf, never become NaN (SPEC 8, 9e).
#[test]
fn far_apex_and_underflowing_theta_give_no_nan() {
    // the decoded fuzz inputs (fuzz/corpus/pairing/regress_theta_underflow and a square
    // with a subnormal nudge)
    let cases: [&[[f64; 2]]; 2] = [
        &[[0.0, 5e-324], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        &[
            [-7e-300, 0.0],
            [-7e-300, -2.0215873059760976e126],
            [1e-300, -1e-300],
            [1e-300, 1e-300],
        ],
    ];
    for c in cases {
        let Ok(p) = Polygon::new(c) else { continue };
        for rule in [Rule::Strict, Rule::Literal] {
            for method in [Method::AllPairs, Method::Auto] {
                let opts = PairingOptions {
                    rule,
                    method,
                    ..PairingOptions::default()
                };
                let g = pairing_graph(&p, &opts).unwrap();
                for pair in &g {
                    assert!(no_nan_pair(pair), "{c:?}: {pair:?}");
                    if let Some(t) = pair.theta {
                        assert!(t > 0.0 && t < std::f64::consts::PI);
                    }
                }
            }
        }
    }
}

/// With `on_edge_tol = 0` a contact is accepted only exactly on its closed edge. The f64
/// squared distance of (3, 1e-170) from edge [(0,0), (6,0)] underflows to 0, and the
/// contact was accepted; now the (exact) on-segment test decides, and distances are hypot.
#[test]
fn zero_tolerance_rejects_an_underflowing_offset() {
    let t = Arc::new(Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap());
    let zero = GripOptions {
        on_edge_tol: 0.0,
        ..GripOptions::default()
    };
    for y in [1e-170, 1e-200, 5e-324, -5e-324] {
        let fixed = [(0, Point::new(3.0, y)), (1, Point::new(4.0, 2.5))];
        let e = Grip::with_options(t.clone(), fixed, 2, zero).unwrap_err();
        assert!(e.to_string().contains("off edge 0"), "{e}");
        // the default tolerance projects it onto the edge
        let g = Grip::with_options(t.clone(), fixed, 2, GripOptions::default()).unwrap();
        assert_eq!(g.fixed()[0].point, Point::new(3.0, 0.0));
    }
    let on = [(0, Point::new(3.0, 0.0)), (1, Point::new(4.0, 2.5))];
    assert!(Grip::with_options(t, on, 2, zero).is_ok());
}

/// Prop 2.5's `c` with a fixed contact at the apex (q2 = 0: a singular system) was NaN;
/// it is `G - A` (the grip is valid: G = (-1, 0), A = (0, 0)).
#[test]
fn prop25_c_with_a_contact_at_the_apex() {
    let p = Polygon::new(&[[-1.0, 0.0], [0.0, 0.0], [0.0, 1.0]]).unwrap();
    let g = Grip::new(
        &p,
        [(0, Point::new(-1.0, 0.0)), (1, Point::new(0.0, 0.0))],
        2,
    )
    .unwrap();
    let c = g.prop25_c();
    assert_eq!((c.x, c.y), (-1.0, 0.0));
    let w = g.centre() - g.apex();
    assert_eq!((w.x, w.y), (c.x, c.y));
}

/// Fuzz finding (grip, 156 runs): at coordinates near 1e271 the blocking angle was NaN
/// (products of the raw edge vectors overflow); grips are scale-invariant (powers of two
/// scale every angle exactly the same), so the angles at 2^k equal those at scale 1, and
/// rho, the circle, the limits and Prop 2.5 stay finite also at 2^-1000 (squares underflow).
#[test]
fn grips_are_scale_invariant_from_2_pow_minus_1000_to_2_pow_900() {
    let base = [[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]];
    let at = |s: f64| {
        let v: Vec<[f64; 2]> = base.iter().map(|[x, y]| [x * s, y * s]).collect();
        let p = Polygon::new(&v).unwrap();
        let g = Grip::new(
            &p,
            [
                (0, Point::new(2.5 * s, 0.0)),
                (2, Point::new(1.0 * s, 2.5 * s)),
            ],
            1,
        )
        .unwrap();
        let angles = [
            g.apex_angle(),
            g.limit(Direction::Ccw).angle,
            g.limit(Direction::Cw).angle,
            g.block_angle(Direction::Ccw).map_or(-1.0, |b| b.angle),
            g.block_angle(Direction::Cw).map_or(-1.0, |b| b.angle),
        ];
        let c = g.prop25_c();
        assert!(g.rho() > 0.0 && g.rho().is_finite(), "rho at {s:e}");
        assert!(c.x.is_finite() && c.y.is_finite(), "prop25_c at {s:e}");
        (angles, g.rho() / s)
    };
    let (one, rho1) = at(1.0);
    for k in [-1000, -540, -300, 300, 540, 900] {
        let s = 2f64.powi(k);
        let (a, rho) = at(s);
        for (x, y) in a.iter().zip(&one) {
            assert!(
                (x - y).abs() <= 1e-12 * y.abs().max(1.0),
                "2^{k}: {a:?} vs {one:?}"
            );
        }
        assert!(
            (rho - rho1).abs() <= 1e-12 * rho1,
            "2^{k}: rho {rho} vs {rho1}"
        );
    }
}

/// Fuzz finding (grip, 3 337 runs): on the subnormal triangle a fixed contact on the edge
/// (0,0)-(5e-324,0) has a foot parameter beyond f64 once the grip turns, and the feet and the
/// pose were NaN (`d * inf` with `d.y = 0`); the feet are projections on the unit direction
/// now: finite, and on the edge's line.
#[test]
fn grip_on_a_subnormal_edge_has_finite_poses() {
    let p = Polygon::new(&[[0.0, 1.0], [5e-324, 0.0], [0.0, 0.0]]).unwrap();
    let (c, d) = p.edge(1);
    let fixed = [
        (2, Point::new(5e-324, 0.5)),
        (1, c + (d - c) * (140.0 / 255.0)),
    ];
    let g = Grip::new(&p, fixed, 0).unwrap();
    for phi in [-0.25, -1e-3, 1e-3, 0.25] {
        let t = g.pose(phi).t;
        assert!(t.x.is_finite() && t.y.is_finite(), "pose({phi}) = {t:?}");
        let x = g.contacts_object(phi);
        assert!(
            x.iter().all(|q| q.x.is_finite() && q.y.is_finite()),
            "{x:?}"
        );
        assert_eq!(x[1].y, 0.0, "the foot on edge 1 lies on its line y = 0");
        for w in g.contacts(phi) {
            assert!(w.x.is_finite() && w.y.is_finite());
        }
        assert!(!g
            .foot_parameter(fingertrack_core::grip::Role::Fixed1, phi)
            .is_nan());
    }
}

/// Fuzz finding (polygon, 916 runs), fixed (exact caliper advance): the diameter of this convex quadrilateral is
/// its edge 3 (5.597e-175, from v3 to v0: the largest of the 6 vertex distances), but
/// `Polygon::diameter` returns 4.238e-175 (edge 2). Its hull has a 7e-192 edge (v1, v2)
/// among 1e-175 ones. Input: fuzz/regressions/polygon/diameter_below_edge.
#[test]
fn diameter_is_the_largest_vertex_distance_on_a_hull_with_a_tiny_edge() {
    let v = [
        [3.1587301655876523e-176, 1.8952380993525914e-175],
        [1.8952380993525914e-175, -3.4746031821464175e-175],
        [0.0, 3.1587301655876516e-176],
        [0.0, 3.1587301655876523e-176],
    ];
    let p = Polygon::new(&v).unwrap();
    let vs = p.vertices();
    let mut brute = 0.0f64;
    for a in vs {
        for b in vs {
            brute = brute.max((a.x - b.x).hypot(a.y - b.y));
        }
    }
    assert!(
        (p.diameter() - brute).abs() <= 1e-12 * brute,
        "{} vs {brute}",
        p.diameter()
    );
}

/// Junk-suite finding (hypothesis, thorough profile), fixed by batch-perf in d9b391b: the
/// acute triangle (0,0), (0,1), (1.99584031e292, 5e-324) is rotatable, and its certificate
/// had a grip centre `(-inf, inf)` on the long edge and NaN schedule points. Input:
/// fuzz/corpus/cycle/regress_long_triangle_certificate.
#[test]
fn certificate_of_a_long_triangle_is_finite() {
    let p = Polygon::new(&[[0.0, 0.0], [0.0, 1.0], [1.99584031e292, 5e-324]]).unwrap();
    let cycles = fingertrack_core::cycle::find_robust_cycles(&p, 9).unwrap();
    assert!(!cycles.is_empty());
    for c in &cycles {
        for g in &c.grip_centres {
            assert!(g.x.is_finite() && g.y.is_finite(), "{:?}", c.grip_centres);
        }
        for s in &c.schedule {
            for q in s.fixed.iter().chain([&s.tracker, &s.place]) {
                assert!(q.point.x.is_finite() && q.point.y.is_finite(), "{s:?}");
            }
        }
    }
}

/// Fuzz finding (polygon, 36 550 runs), fixed (exact fallback): a CCW sliver triangle (exact area about
/// 1e-327, which rounds to 0) has `area() = -9.63e-316`: negative. The fused
/// multiply-add error terms of the 1e-299-scale products fall in the subnormal range and
/// are inexact. Expected `area() >= 0` (0 here). Input: fuzz/regressions/polygon/negative_area.
#[test]
fn area_of_a_ccw_sliver_is_not_negative() {
    let p = Polygon::new(&[
        [-8.0, -1.2000000000000027e-299],
        [-8.0, -1.1999999999999972e-299],
        [-7.9999999999999645, 3.197442310920451e-14],
    ])
    .unwrap();
    assert!(p.area() >= 0.0, "{:e}", p.area());
}

/// Junk-suite finding (session 2, at the end): the acute triangle (0,0), (0,1),
/// (2^1023, 5e-324) cannot be rescaled exactly (its magnitudes span 2^-1074..2^1023), and its
/// certificate's doubled forms (about 2^1024) overflowed: a grip centre (-inf, inf), an
/// infinite landing distance and NaN schedule points. The certificate halves them before
/// rounding now.
#[test]
fn certificate_of_a_triangle_at_f64_max_is_finite() {
    let p = Polygon::new(&[[0.0, 0.0], [0.0, 1.0], [8.98846567431158e307, 5e-324]]).unwrap();
    let cycles = fingertrack_core::cycle::find_robust_cycles(&p, 9).unwrap();
    assert!(!cycles.is_empty());
    for c in &cycles {
        assert!(c.landing_distances.iter().all(|x| x.is_finite()), "{c:?}");
        for g in &c.grip_centres {
            assert!(g.x.is_finite() && g.y.is_finite(), "{:?}", c.grip_centres);
        }
        for s in &c.schedule {
            for q in s.fixed.iter().chain([&s.tracker, &s.place]) {
                assert!(q.point.x.is_finite() && q.point.y.is_finite(), "{s:?}");
            }
        }
    }
}
