//! Robust cycles on the worked vectors (TV3, TV4, TV6), the exact ties of SPEC 5 and the
//! paper's counter-examples (SPEC 11 item 12).
#![allow(clippy::needless_range_loop)]

use fingertrack_core::cycle::{
    check_walk, find_robust_cycle, find_robust_cycles, landing_solution, search_cycles, step_graph,
    LandingSolution, LapMap, Proof, SearchOptions, WalkCheck, WalkFailure,
};
use fingertrack_core::grip::Direction;
use fingertrack_core::numeric::Rational;
use fingertrack_core::Polygon;
use std::f64::consts::PI;

fn vectors() -> serde_json::Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/fixtures/test_vectors.json"
    );
    let text = std::fs::read_to_string(path).expect("tests/fixtures/test_vectors.json");
    serde_json::from_str(&text).unwrap()
}

fn points(v: &serde_json::Value) -> Vec<[f64; 2]> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|q| [q[0].as_f64().unwrap(), q[1].as_f64().unwrap()])
        .collect()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + b.abs())
}

#[test]
fn tv4_hexagons_cycle_0_4_2() {
    let tv = vectors();
    for (name, tol) in [("TV4_hexagon_integer", 1e-12), ("TV4_hexagon", 1e-12)] {
        let t = &tv[name];
        let p = Polygon::new(&points(&t["vertices_ccw"])).unwrap();
        let cycles = find_robust_cycles(&p, 9).unwrap();
        let c = &cycles[0];
        assert_eq!(c.edges, vec![0, 4, 2], "{name}");
        assert_eq!(c.direction, Direction::Ccw);
        assert_eq!(c.lap, LapMap::Reflection);
        assert!(close(c.rotation_per_lap, PI, 1e-14));
        let x = floats(&t["x"]);
        for k in 0..3 {
            assert!(close(c.landing_distances[k], x[k], tol), "{name} x{k}");
        }
        let apexes = points(&t["apexes"]);
        for k in 0..3 {
            assert!(close(c.apexes[k].x, apexes[k][0], 1e-12));
            assert!(close(c.apexes[k].y, apexes[k][1], 1e-12));
        }
        let g0 = points(&serde_json::json!([t["start_G"]]))[0];
        assert!(close(c.grip_centres[0].x, g0[0], 1e-12) && c.grip_centres[0].y.abs() < 1e-12);
        // the blocked configurations: G after each step is the next grip centre, landing at
        // the listed distance from the step's apex
        for (k, b) in t["blocked_configs"].as_array().unwrap().iter().enumerate() {
            let g = points(&serde_json::json!([b["G_obj"]]))[0];
            let next = &c.grip_centres[(k + 1) % 3];
            assert!(
                close(next.x, g[0], 1e-12) && (next.y - g[1]).abs() < 1e-9,
                "{name} {k}"
            );
            assert!(close(
                c.apex_distances[k],
                b["land_dist_from_apex"].as_f64().unwrap(),
                1e-12
            ));
            assert!(close(
                c.step_angles[k],
                b["rotation"].as_f64().unwrap(),
                1e-12
            ));
        }
        // the landing distances solve Theorem 3.7's system with l = (6, 5.385, 6.403) (x 20)
        let l = floats(&t["l"]);
        match landing_solution(&l).unwrap() {
            LandingSolution::Unique(xs) => {
                for k in 0..3 {
                    assert!(close(xs[k], c.landing_distances[k], 1e-12));
                }
            }
            other => panic!("{other:?}"),
        }
        // the clockwise direction is the same cycle run backwards
        let cw = cycles
            .iter()
            .find(|q| q.direction == Direction::Cw)
            .unwrap();
        assert_eq!(cw.edges, vec![0, 2, 4]);
        // the two 3-cycles, then their powers (run twice, three times: walks of their own)
        assert_eq!(
            cycles.iter().map(|q| q.len()).collect::<Vec<_>>(),
            [3, 3, 6, 6, 9, 9],
            "{name}: {:?}",
            cycles.iter().map(|q| &q.edges).collect::<Vec<_>>()
        );
    }
}

#[test]
fn tv4_step_graph_matches_the_pair_table() {
    let tv = vectors();
    let t = &tv["TV4_hexagon_integer"];
    let p = Polygon::new(&points(&t["vertices_ccw"])).unwrap();
    let g = step_graph(&p).unwrap();
    let edges: Vec<(usize, usize)> = g.nodes.iter().map(|n| n.edges).collect();
    assert_eq!(edges, vec![(0, 2), (0, 4), (2, 0), (2, 4), (4, 0), (4, 2)]);
    for want in t["pairs"].as_array().unwrap() {
        let Some(rho) = want["rho_interval"].as_array() else {
            continue;
        };
        let (i, j) = (
            want["i"].as_u64().unwrap() as usize,
            want["j"].as_u64().unwrap() as usize,
        );
        for (a, b) in [(i, j), (j, i)] {
            let n = g.nodes.iter().find(|n| n.edges == (a, b)).unwrap();
            assert!(close(n.rho_interval.0, rho[0].as_f64().unwrap(), 1e-12));
            assert!(close(n.rho_interval.1, rho[1].as_f64().unwrap(), 1e-12));
            assert!(close(n.theta, want["theta"].as_f64().unwrap(), 1e-12));
            assert!(!n.rho_lower_open);
        }
    }
    // one arc per node: (0,4) -> (4,2) -> (2,0) -> (0,4) ccw and its reverse cw
    assert_eq!(g.arcs.len(), 6);
    for a in &g.arcs {
        let (from, to) = (g.nodes[a.from], g.nodes[a.to]);
        assert_eq!(from.edges.1, to.edges.0);
        assert_eq!(a.tracker, to.edges.1);
        assert_eq!(from.direction, to.direction);
        assert!(a.landing_range.0 <= a.landing_range.1);
        assert!(a.landing_range.0 >= from.rho_interval.0 - 1e-9);
        assert!(a.landing_range.1 <= from.rho_interval.1 + 1e-9);
    }
}

#[test]
fn tv6_linear_system() {
    let tv = vectors();
    let t = &tv["TV6_linear_system"];
    for key in ["odd", "odd5"] {
        let l = floats(&t[key]["l"]);
        let x = floats(&t[key]["x"]);
        assert_eq!(landing_solution(&l).unwrap(), LandingSolution::Unique(x));
    }
    let l = floats(&t["even_unsolvable"]["l"]);
    assert_eq!(
        landing_solution(&l).unwrap(),
        LandingSolution::Inconsistent {
            alternating_sum: t["even_unsolvable"]["alternating_sum"].as_f64().unwrap()
        }
    );
    // x = (s, 1 - s, 1 + s, 2 - s)
    let l = floats(&t["even_solvable"]["l"]);
    assert_eq!(
        landing_solution(&l).unwrap(),
        LandingSolution::Family {
            base: vec![0.0, 1.0, 1.0, 2.0]
        }
    );
    assert!(landing_solution(&[]).is_err());
}

#[test]
fn tv3_triangle_robust_cycle() {
    let tv = vectors();
    let t = &tv["TV1_triangle"];
    let v: Vec<[f64; 2]> = ["A", "B", "C"]
        .iter()
        .map(|k| points(&serde_json::json!([t[*k]]))[0])
        .collect();
    let p = Polygon::new(&v).unwrap();
    let c = find_robust_cycle(&p, 9).unwrap().unwrap();
    let tl = &tv["TV3_robust_3cycle"]["tangent_lengths"];
    // edges AB = 0, BC = 1, CA = 2; ccw the apexes come A, C, B (FINDINGS 7)
    assert_eq!(c.edges, vec![0, 2, 1]);
    let x0 = tv["TV3_robust_3cycle"]["X0"][0].as_f64().unwrap();
    assert!(close(c.grip_centres[0].x, x0, 1e-12));
    assert!(close(
        c.apex_distances[0],
        tl["xA"].as_f64().unwrap(),
        1e-12
    ));
    assert!(close(
        c.apex_distances[1],
        tl["xC"].as_f64().unwrap(),
        1e-12
    ));
    assert!(close(
        c.apex_distances[2],
        tl["xB"].as_f64().unwrap(),
        1e-12
    ));
    assert!(close(c.rotation_per_lap, PI, 1e-14));
    assert_eq!(c.fingers, 3);
}

fn rat(n: i64, d: i64) -> Rational {
    Rational::new(n.into(), d.into())
}

#[test]
fn spec5_exact_tie_quadrilateral() {
    // Integer version: slack exactly 0 in the apex-A step, still feasible (closed ends).
    let q = Polygon::new(&[[45.0, 0.0], [150.0, 0.0], [75.0, 100.0], [27.0, 36.0]]).unwrap();
    let cycles = find_robust_cycles(&q, 9).unwrap();
    // two 3-cycles and their powers (run twice, three times), which keep the zero slack
    assert_eq!(cycles.len(), 6);
    assert!(cycles[2..]
        .iter()
        .all(|q| q.slack.value == 0.0 && q.len() % 3 == 0));
    let c = &cycles[0];
    assert_eq!(
        (c.edges.clone(), c.direction),
        (vec![0, 2, 1], Direction::Ccw)
    );
    assert_eq!(c.slack.value, 0.0);
    assert_eq!(c.slack.min_margin, 0.0);
    assert_eq!(c.slack.steps[0].fixed_lower, 0.0); // the apex-A step
                                                   // exact check of the tie in rationals: T = (0,0), (150,0), (75,100) has sides 150, 125,
                                                   // 125; the tangent length at A is s - a = 200 - 125 = 75; the interval's lower end is
                                                   // max(a)/cos A = 45 / (3/5) = 75 (edge 0 starts 45 from A, edge 2 ends at (27, 36),
                                                   // 45 from A)
    let x_star = rat(400, 2) - rat(125, 1);
    let lower = rat(45, 1) / rat(3, 5);
    assert_eq!(x_star, lower);
    assert_eq!(c.apex_distances[0], 75.0);
    // Decimal version: the same tie is broken by binary rounding (slack -3.7e-16): infeasible
    let d = Polygon::new(&[[4.5, 0.0], [15.0, 0.0], [7.5, 10.0], [2.7, 3.6]]).unwrap();
    let s = search_cycles(&d, &SearchOptions::default()).unwrap();
    assert!(s.cycles.is_empty());
    assert_eq!(s.proof, Proof::EmptyFixedPoint);
    assert_eq!(
        check_walk(&d, &[0, 2, 1]).unwrap(),
        WalkCheck::Infeasible(WalkFailure::Intervals)
    );
    // naive f64 says feasible: x* - max(a)/cos A computed in floats is not negative
    let (a, b, cc) = ([0.0f64, 0.0], [15.0f64, 0.0], [7.5f64, 10.0]);
    let len = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
    let s2 = 0.5 * (len(a, b) + len(b, cc) + len(cc, a));
    let naive_x = s2 - len(b, cc);
    let cos_a = 7.5 / len(a, cc);
    assert!(naive_x - 4.5 / cos_a >= 0.0);
}

fn regular(n: usize, r: f64, phase: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let t = phase + 2.0 * PI * k as f64 / n as f64;
            [r * t.cos(), r * t.sin()]
        })
        .collect()
}

#[test]
fn regular_pentagon_star_cycle_fails_the_tracker_condition() {
    // every pair (i, i+2) is strict (theta = 36 degrees) and compatible; the star walk
    // satisfies the interval conditions (x_j > 0, x_{k+1} in I_k) but the tracker leaves
    // its edge (FINDINGS 8)
    for phase in [0.0, 0.1, 0.7] {
        let p = Polygon::new(&regular(5, 1.0, phase)).unwrap();
        let g = step_graph(&p).unwrap();
        assert_eq!(g.nodes.len(), 10);
        assert_eq!(g.arcs.len(), 10);
        let star_edges = [0usize, 2, 4, 1, 3];
        for star in [star_edges, [0, 3, 1, 4, 2]] {
            assert_eq!(
                check_walk(&p, &star).unwrap(),
                WalkCheck::Infeasible(WalkFailure::Tracker)
            );
        }
        assert!(find_robust_cycles(&p, 9).unwrap().is_empty());
        // by symmetry the star's l_k are all equal, so Theorem 3.7's x_k = l / 2 > 0: the
        // paper's criterion "all x_j > 0" accepts it
        let apex = |a: usize, b: usize| {
            let (p0, p1) = (p.vertex(a), p.vertex(a + 1));
            let (q0, q1) = (p.vertex(b), p.vertex(b + 1));
            let (u, w) = (p1 - p0, q1 - q0);
            let s = ((q0 - p0).x * w.y - (q0 - p0).y * w.x) / (u.x * w.y - u.y * w.x);
            p0 + u * s
        };
        let l: Vec<f64> = (0..5)
            .map(|k| {
                let e = |q: usize| star_edges[(k + q) % 5];
                (apex(e(4), e(0)) - apex(e(0), e(1))).norm()
            })
            .collect();
        match landing_solution(&l).unwrap() {
            LandingSolution::Unique(x) => assert!(x.iter().all(|&v| v > 0.0)),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn backtracking_mixed_sense_and_non_pairs_are_named() {
    let h = Polygon::new(&[
        [12.0, 0.0],
        [102.0, 0.0],
        [108.0, 15.0],
        [48.0, 90.0],
        [36.0, 90.0],
        [4.0, 10.0],
    ])
    .unwrap();
    assert_eq!(
        check_walk(&h, &[0, 1, 2]).unwrap(),
        WalkCheck::Infeasible(WalkFailure::NotStrictPair { step: 0 })
    );
    assert_eq!(
        check_walk(&h, &[0, 4, 0, 4]).unwrap(),
        WalkCheck::Infeasible(WalkFailure::Backtrack { step: 0 })
    );
    assert_eq!(
        check_walk(&h, &[0, 4, 2, 0, 2, 4]).unwrap(),
        WalkCheck::Infeasible(WalkFailure::Backtrack { step: 2 })
    );
    assert_eq!(
        check_walk(&h, &[0, 9, 2]).unwrap(),
        WalkCheck::Infeasible(WalkFailure::BadEdge { step: 1 })
    );
    // the certificate of a given walk keeps its rotation
    let WalkCheck::Feasible(c) = check_walk(&h, &[4, 2, 0]).unwrap() else {
        panic!()
    };
    assert_eq!(c.edges, vec![4, 2, 0]);
    assert!(close(c.landing_distances[2], 70.17959430298345, 1e-12)); // x on edge 0
}

#[test]
fn schedule_of_a_three_cycle() {
    let h = Polygon::new(&[
        [12.0, 0.0],
        [102.0, 0.0],
        [108.0, 15.0],
        [48.0, 90.0],
        [36.0, 90.0],
        [4.0, 10.0],
    ])
    .unwrap();
    let c = find_robust_cycle(&h, 9).unwrap().unwrap();
    assert_eq!(c.schedule.len(), 3);
    for (k, st) in c.schedule.iter().enumerate() {
        let e = |r: usize| c.edges[(k + r) % 3];
        assert_eq!(st.fixed[0].edge, e(0));
        assert_eq!(st.fixed[1].edge, e(1));
        assert_eq!(st.tracker.edge, e(2));
        assert_eq!(st.place.edge, e(0)); // E_{k+3} = E_k
        assert_eq!(st.fixed[0].finger, k % 3);
        assert_eq!(st.fixed[1].finger, (k + 1) % 3);
        assert_eq!(st.tracker.finger, (k + 2) % 3);
        assert_eq!(st.release, st.fixed[0].finger);
        assert_eq!(st.place.finger, st.release);
        // the placed finger sits at the foot of the next grip centre on E_k
        let g1 = c.grip_centres[(k + 1) % 3];
        let (a, b) = (h.vertex(e(0)), h.vertex(e(0) + 1));
        let d = b - a;
        let t = (g1 - a).dot(&d) / d.norm_squared();
        let foot = a + d * t;
        assert!((foot - st.place.point).norm() < 1e-9);
        assert!((st.fixed[0].point - c.grip_centres[k]).norm() == 0.0);
        // the next step's fixed finger on E_{k+2} is this step's tracker... at its end: the
        // foot of F_{k+1} on E_{k+2} is the next step's second fixed contact
        let next = &c.schedule[(k + 1) % 3];
        assert_eq!(next.fixed[1].finger, st.tracker.finger);
    }
}

#[test]
fn compatible_cycle_with_positive_landings_is_not_a_cycle() {
    // docs/errata.md item 12: a corner-cut triangle whose 3-cycle is in the step graph
    // (strict pairs, one sense, compatible) with every Theorem 3.7 x_j > 0, yet the incircle
    // touch point on edge 0 lies outside its interval
    let h = Polygon::new(&[
        [17.0, 0.0],
        [53.0, 0.0],
        [62.0, 16.0],
        [44.0, 47.0],
        [28.0, 47.0],
        [8.0, 14.0],
    ])
    .unwrap();
    let g = step_graph(&h).unwrap();
    let idx = |e: (usize, usize)| g.nodes.iter().position(|n| n.edges == e).unwrap();
    for (a, b) in [((0, 4), (4, 2)), ((4, 2), (2, 0)), ((2, 0), (0, 4))] {
        assert!(g.arcs.iter().any(|r| r.from == idx(a) && r.to == idx(b)));
    }
    // Theorem 3.7's landing distances from the apexes of lines 0, 4, 2
    let apex = |a: usize, b: usize| {
        let (p0, p1) = (h.vertex(a), h.vertex(a + 1));
        let (q0, q1) = (h.vertex(b), h.vertex(b + 1));
        let (u, w) = (p1 - p0, q1 - q0);
        let s = ((q0 - p0).x * w.y - (q0 - p0).y * w.x) / (u.x * w.y - u.y * w.x);
        p0 + u * s
    };
    let e = [0usize, 4, 2];
    let v: Vec<_> = (0..3).map(|k| apex(e[k], e[(k + 1) % 3])).collect();
    let l: Vec<f64> = (0..3).map(|k| (v[k] - v[(k + 2) % 3]).norm()).collect();
    let LandingSolution::Unique(x) = landing_solution(&l).unwrap() else {
        panic!()
    };
    assert!(x.iter().all(|&t| t > 0.0));
    assert_eq!(
        check_walk(&h, &e).unwrap(),
        WalkCheck::Infeasible(WalkFailure::Intervals)
    );
    assert!(find_robust_cycles(&h, 9).unwrap().is_empty());
}

/// The seeds `s < 20000` of the rotatable `random_convex_polygon(8, s)` (the first part of
/// the differential corpus: 93 octagons, 186 certified walks).
const ROTATABLE_OCTAGON_SEEDS: [u64; 93] = [
    90, 98, 132, 339, 477, 748, 1225, 1367, 1474, 1536, 1562, 1943, 1985, 2015, 2025, 2080, 2290,
    2721, 2787, 3324, 3473, 3594, 3596, 3666, 3858, 4461, 4845, 4846, 4888, 4889, 5292, 5538, 5775,
    5789, 5840, 5844, 6393, 7848, 7877, 8314, 8383, 8437, 8498, 8603, 8731, 8787, 8903, 9361, 9383,
    10012, 10256, 10870, 10904, 10945, 11364, 11607, 11661, 11944, 12204, 12365, 12471, 12919,
    13219, 13800, 13864, 13975, 14230, 14261, 14704, 15031, 15183, 15532, 15640, 15939, 15947,
    16138, 16284, 16344, 16711, 16860, 16957, 17462, 17502, 17604, 17845, 18008, 18320, 18498,
    18511, 18845, 19313, 19491, 19628,
];

/// Profiling driver of the walk checks and certificates (ignored: run it under
/// `valgrind --tool=callgrind`): `analyze` on the rotatable octagons of the differential
/// corpus only, `FT_PROFILE_REPEAT` times (default 1); `check_graph_walk`'s inclusive count
/// divided by 186 times the repeat count is the cost of one certified walk. Checks that every
/// one of them is rotatable with a cycle.
#[test]
#[ignore]
fn profile_rotatable_octagons() {
    use fingertrack_core::analysis::{analyze, AnalysisOptions};
    let repeat: usize = std::env::var("FT_PROFILE_REPEAT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let rings: Vec<Vec<[f64; 2]>> = ROTATABLE_OCTAGON_SEEDS
        .iter()
        .map(|&s| fingertrack_core::random::random_convex_polygon(8, s).unwrap())
        .collect();
    let polys: Vec<Polygon> = rings.iter().map(|r| Polygon::new(r).unwrap()).collect();
    let opts = AnalysisOptions::default();
    let mut cycles = 0usize;
    for _ in 0..repeat {
        for p in &polys {
            let a = analyze(p, &opts).unwrap();
            cycles += usize::from(a.cycle.is_some());
        }
    }
    assert_eq!(cycles, repeat * polys.len());
    eprintln!("{cycles} rotatable analyses");
}
