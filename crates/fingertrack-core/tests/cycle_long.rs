//! Robust cycles longer than triangles (m = 5, 6, 7, 9) through `fingertrack_core`: the
//! polygons of `tests/fixtures/cycles_long.json` (pinwheels with star cycles {5/2}, {7/3},
//! {9/4}; a rational tangential quadrilateral and a non-convex dented copy, with identity
//! 6-walks; quadrilaterals and a lattice pentagon with 9-walks made of three triangle laps),
//! whose cycles the Python tests (`tests/test_cycles_long.py`) verify independently (world-frame re-simulation, replay,
//! Theorem 3.7 in exact arithmetic). Here: the search and `analysis::analyze` give the same
//! list as recorded there, every certificate is internally consistent (recomputed with
//! plain f64 code from the vertices), `check_walk` agrees on every rotation of each walk,
//! and the failures named on the known non-cycles are the right ones.
#![allow(clippy::needless_range_loop)]

use fingertrack_core::analysis::{analyze, AnalysisOptions, Reason, Verdict};
use fingertrack_core::cycle::{
    check_walk, find_robust_cycle, find_robust_cycles, search_cycles, LapMap, RobustCycle,
    SearchOptions, WalkCheck, WalkFailure,
};
use fingertrack_core::grip::Direction;
use fingertrack_core::Polygon;
use std::f64::consts::PI;

type P2 = [f64; 2];

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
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
fn pt(p: &fingertrack_core::geometry::Point) -> P2 {
    [p.x, p.y]
}

/// A recorded cycle: edges, ccw, lap map is identity, rotation per lap, landing distances.
type Recorded = (Vec<usize>, bool, bool, f64, Vec<f64>);

struct Case {
    name: String,
    vertices: Vec<P2>,
    convex: bool,
    cycles: Vec<Recorded>,
}

fn fixture() -> Vec<Case> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/fixtures/cycles_long.json"
    );
    let text = std::fs::read_to_string(path).expect("tests/fixtures/cycles_long.json");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut out = Vec::new();
    for (name, rec) in v.as_object().unwrap() {
        let vertices = rec["vertices"]
            .as_array()
            .unwrap()
            .iter()
            .map(|q| [q[0].as_f64().unwrap(), q[1].as_f64().unwrap()])
            .collect();
        let cycles = rec["cycles"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                (
                    c["edges"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|e| e.as_u64().unwrap() as usize)
                        .collect(),
                    c["direction"] == "ccw",
                    c["lap_map"] == "identity",
                    c["rotation_per_lap"].as_f64().unwrap(),
                    c["landing_distances"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect(),
                )
            })
            .collect();
        out.push(Case {
            name: name.clone(),
            vertices,
            convex: rec["convex"].as_bool().unwrap(),
            cycles,
        });
    }
    out
}

/// Edge lines from the vertices (plain f64).
struct Lines {
    v: Vec<P2>,
}

impl Lines {
    fn seg(&self, e: usize) -> (P2, P2) {
        let n = self.v.len();
        (self.v[e % n], self.v[(e + 1) % n])
    }
    fn apex(&self, i: usize, j: usize) -> P2 {
        let ((a, a1), (b, b1)) = (self.seg(i), self.seg(j));
        let (u, w) = (sub(a1, a), sub(b1, b));
        let s = cross(sub(b, a), w) / cross(u, w);
        [a[0] + s * u[0], a[1] + s * u[1]]
    }
    /// Unit direction from `v` along line `e` toward the edge.
    fn ray(&self, v: P2, e: usize) -> P2 {
        let (a, b) = self.seg(e);
        let d = sub(b, a);
        let l = norm(d);
        let t = [d[0] / l, d[1] / l];
        let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        if dot(sub(mid, v), t) > 0.0 {
            t
        } else {
            [-t[0], -t[1]]
        }
    }
    /// Foot of `g` on line `e` and its signed margin from the ends of the edge.
    fn foot(&self, g: P2, e: usize) -> (P2, f64) {
        let (a, b) = self.seg(e);
        let d = sub(b, a);
        let l = norm(d);
        let s = dot(sub(g, a), d) / l;
        ([a[0] + d[0] * s / l, a[1] + d[1] * s / l], s.min(l - s))
    }
}

fn close(a: P2, b: P2, tol: f64) -> bool {
    norm(sub(a, b)) <= tol
}

/// Every field of a certificate recomputed from the vertices.
fn check_certificate(p: &Polygon, c: &RobustCycle) {
    let l = Lines {
        v: p.vertices_array(),
    };
    let diam = p.diameter();
    let tol = 1e-9 * diam;
    let m = c.len();
    assert!(m >= 3 && c.apexes.len() == m && c.step_angles.len() == m);
    assert_eq!(c.fingers, if m == 3 { 3 } else { 4 });
    let want_sense = if c.direction == Direction::Ccw {
        1.0
    } else {
        -1.0
    };
    let mut total = 0.0;
    for k in 0..m {
        let (ei, ej, ek, el) = (
            c.edges[k],
            c.edges[(k + 1) % m],
            c.edges[(k + 2) % m],
            c.edges[(k + 3) % m],
        );
        let v = l.apex(ei, ej);
        assert!(close(pt(&c.apexes[k]), v, tol), "apex {k}");
        let (ui, uj) = (l.ray(v, ei), l.ray(v, ej));
        assert_eq!(cross(ui, uj).signum(), want_sense, "sense of step {k}");
        let theta = cross(ui, uj).abs().atan2(dot(ui, uj));
        assert!(theta < PI / 2.0);
        assert!((c.step_angles[k] - theta).abs() < 1e-12, "theta {k}");
        total += theta;
        // F_k on E_k at rho_k from V_k; it lands at F_{k+1} = V_k + rho_k u_j
        let f = pt(&c.grip_centres[k]);
        let f1 = pt(&c.grip_centres[(k + 1) % m]);
        let rho = c.apex_distances[k];
        assert!(rho > 0.0);
        assert!(
            close(f, [v[0] + rho * ui[0], v[1] + rho * ui[1]], tol),
            "F_{k}"
        );
        assert!(
            close(f1, [v[0] + rho * uj[0], v[1] + rho * uj[1]], tol),
            "F_{k}+1"
        );
        assert!((c.landing_distances[(k + 1) % m] - rho).abs() <= tol);
        let (_, mf) = l.foot(f, ei);
        assert!(mf >= -tol);
        // the schedule of step k
        let s = &c.schedule[k];
        assert_eq!(s.step, k);
        assert_eq!(
            (s.fixed[0].edge, s.fixed[1].edge, s.tracker.edge),
            (ei, ej, ek)
        );
        assert_eq!(s.place.edge, el);
        assert!(close(pt(&s.fixed[0].point), f, tol));
        let (q, mq) = l.foot(f, ej);
        assert!(close(pt(&s.fixed[1].point), q, tol) && mq >= -tol);
        let (t, mt) = l.foot(f, ek);
        assert!(close(pt(&s.tracker.point), t, tol) && mt >= -tol);
        let (r, mr) = l.foot(f1, el);
        assert!(close(pt(&s.place.point), r, tol) && mr >= -tol);
        assert_eq!(s.release, s.fixed[0].finger);
        // the documented numbering: the finger in role r (fixed, fixed, tracker, placed)
        // at step k is (k + r) mod fingers; with 4 fingers the placed one is free
        let nf = c.fingers;
        assert_eq!(
            [
                s.fixed[0].finger,
                s.fixed[1].finger,
                s.tracker.finger,
                s.place.finger
            ],
            [k % nf, (k + 1) % nf, (k + 2) % nf, (k + 3) % nf]
        );
    }
    assert!((c.rotation_per_lap - total).abs() < 1e-12);
    // m pi - 2 pi w, w whole turns of the normals, 1 <= w < m / 2
    let w = (m as f64 * PI - total) / (2.0 * PI);
    assert!((w - w.round()).abs() < 1e-9 && w.round() >= 1.0 && 2.0 * w.round() < m as f64);
    // the slack: the smallest step margin, divided by the diameter
    let smallest = c
        .slack
        .steps
        .iter()
        .flat_map(|s| {
            [
                s.fixed_lower,
                s.fixed_upper,
                s.tracker_lower,
                s.tracker_upper,
            ]
        })
        .fold(f64::INFINITY, f64::min);
    assert!(c.slack.min_margin >= 0.0);
    assert!((smallest - c.slack.min_margin).abs() <= 1e-12 * diam);
    assert!((c.slack.value - c.slack.min_margin / diam).abs() <= 1e-15);
    // the lap map: odd m reflects (x* unique), even m is an identity family, in every
    // polygon: on line E_k the apexes V_{k-1} and V_k lie on opposite sides of F_k (were
    // they on the same side, G would turn onto E_k and off it in opposite senses, as both
    // wedges hold the inner side of E_k), so each step maps x_k -> l_k - x_k
    match c.lap {
        LapMap::Reflection => assert!(m % 2 == 1 && c.free_range.is_none()),
        LapMap::Identity => {
            let (lo, hi) = c.free_range.unwrap();
            assert!(m.is_multiple_of(2) && lo < hi);
            assert!((c.landing_distances[0] - 0.5 * (lo + hi)).abs() <= tol);
        }
    }
}

#[test]
fn search_and_analyze_give_the_recorded_cycles() {
    let mut lengths = [0usize; 10];
    let cases = fixture();
    assert_eq!(cases.len(), 8);
    for case in &cases {
        let p = Polygon::new(&case.vertices).unwrap();
        assert_eq!(p.is_convex(), case.convex, "{}", case.name);
        assert!(!p.input_reversed());
        let got = find_robust_cycles(&p, 9).unwrap();
        assert_eq!(got.len(), case.cycles.len(), "{}", case.name);
        for (c, (edges, ccw, identity, rot, x)) in got.iter().zip(&case.cycles) {
            assert_eq!(&c.edges, edges, "{}", case.name);
            assert_eq!(c.direction == Direction::Ccw, *ccw);
            assert_eq!(c.lap == LapMap::Identity, *identity);
            assert!((c.rotation_per_lap - rot).abs() < 1e-12);
            for k in 0..c.len() {
                assert!((c.landing_distances[k] - x[k]).abs() <= 1e-12 * (1.0 + x[k]));
            }
            check_certificate(&p, c);
            lengths[c.len()] += 1;
        }
        let a = analyze(&p, &AnalysisOptions::default()).unwrap();
        assert_eq!(
            (a.verdict, a.reason),
            (Verdict::Rotatable, Reason::CycleFound)
        );
        let first = find_robust_cycle(&p, 9).unwrap().unwrap();
        assert_eq!(a.cycle.as_ref().unwrap(), &first);
        assert_eq!(first, got[0]);
        // the search is complete, and on convex input the m = 4, 5 pruning changes nothing
        let opts = SearchOptions {
            prune_convex_lengths: false,
            ..SearchOptions::default()
        };
        let s = search_cycles(&p, &opts).unwrap();
        assert!(s.complete());
        assert_eq!(s.cycles, got, "{}", case.name);
    }
    assert_eq!(
        lengths,
        // the 16 3-cycles run twice and three times are walks of their own (powers)
        [0, 0, 0, 16, 0, 2, 4 + 16, 1, 0, 15 + 16],
        "m = 3..9 as recorded by the Python tests"
    );
}

#[test]
fn check_walk_agrees_on_every_rotation_and_reversed_walks_turn_the_other_way() {
    for case in fixture() {
        let p = Polygon::new(&case.vertices).unwrap();
        for c in find_robust_cycles(&p, 9).unwrap() {
            let m = c.len();
            for r in 0..m {
                let walk: Vec<usize> = (0..m).map(|k| c.edges[(k + r) % m]).collect();
                let WalkCheck::Feasible(d) = check_walk(&p, &walk).unwrap() else {
                    panic!("{}: {walk:?} should be feasible", case.name)
                };
                assert_eq!(d.edges, walk);
                assert_eq!(d.direction, c.direction);
                assert!((d.rotation_per_lap - c.rotation_per_lap).abs() < 1e-12);
                for k in 0..m {
                    assert!(close(
                        pt(&d.grip_centres[k]),
                        pt(&c.grip_centres[(k + r) % m]),
                        1e-9 * p.diameter()
                    ));
                }
                check_certificate(&p, &d);
            }
            // the same edges run backwards turn the other way around each apex: the
            // reversed walk is the other direction's walk, on the same lines
            let rev: Vec<usize> = c.edges.iter().rev().cloned().collect();
            if let WalkCheck::Feasible(d) = check_walk(&p, &rev).unwrap() {
                assert_ne!(d.direction, c.direction);
            }
        }
    }
}

fn regular(k: usize, r: f64, phase: f64) -> Vec<P2> {
    (0..k)
        .map(|j| {
            let a = 2.0 * PI * (j as f64 + phase) / k as f64;
            [(r * a.cos()).round(), (r * a.sin()).round()]
        })
        .collect()
}

#[test]
fn star_cycles_of_the_plain_regular_polygons_fail_at_the_tracker() {
    // the pinwheels' star cycles need their longer sides: on the regular k-gon the same
    // walks meet the interval conditions and fail only the tracker's (FINDINGS 8)
    for (k, step) in [(5usize, 3usize), (7, 4), (9, 5)] {
        let p = Polygon::new(&regular(k, 1000.0, 0.0)).unwrap();
        let walk: Vec<usize> = (0..k).map(|i| (i * step) % k).collect();
        assert_eq!(
            check_walk(&p, &walk).unwrap(),
            WalkCheck::Infeasible(WalkFailure::Tracker),
            "{k}"
        );
        assert!(find_robust_cycles(&p, 9)
            .unwrap()
            .iter()
            .all(|c| c.len() == 3));
    }
}

#[test]
fn four_step_walks_and_drifting_compositions_are_never_cycles() {
    // A step turns the inward normals by pi - theta_k in (pi/2, pi): four steps cannot
    // close a whole number of turns, in any polygon. And the composition of two distinct
    // triangle laps on a generic polygon translates the landing point: it drifts.
    let (mut identities, mut drifts) = (0, 0);
    for case in fixture() {
        let p = Polygon::new(&case.vertices).unwrap();
        let n = p.n();
        for w in 0..n * n * n * n {
            let walk = [w % n, (w / n) % n, (w / n / n) % n, (w / n / n / n) % n];
            assert!(
                !check_walk(&p, &walk).unwrap().is_feasible(),
                "{} {walk:?}",
                case.name
            );
            if w > 20000 {
                break;
            }
        }
        let threes: Vec<RobustCycle> = find_robust_cycles(&p, 3).unwrap();
        for (ia, a) in threes.iter().enumerate() {
            for b in &threes[ia + 1..] {
                if a.direction != b.direction {
                    continue;
                }
                // a shared edge e: a's lap from e, then b's lap from e
                let Some(&e) = a.edges.iter().find(|e| b.edges.contains(e)) else {
                    continue;
                };
                let from = |c: &RobustCycle| {
                    let r = c.edges.iter().position(|&x| x == e).unwrap();
                    (0..3).map(|k| c.edges[(k + r) % 3]).collect::<Vec<usize>>()
                };
                let walk: Vec<usize> = [from(a), from(b)].concat();
                let res = check_walk(&p, &walk).unwrap();
                if case.name.contains("tangential") {
                    // a common incircle: the drift is exactly 0, an identity lap
                    let WalkCheck::Feasible(d) = res else {
                        panic!("{walk:?}: {res:?}")
                    };
                    assert_eq!(d.lap, LapMap::Identity);
                    identities += 1;
                } else {
                    assert!(
                        matches!(res, WalkCheck::Infeasible(WalkFailure::Drift { .. })),
                        "{} {walk:?} {res:?}",
                        case.name
                    );
                    drifts += 1;
                }
            }
        }
    }
    assert!(identities >= 2 && drifts >= 4, "{identities} {drifts}");
}

#[test]
fn star_cycle_with_exact_tracker_ties_and_a_perturbation() {
    // tests/test_cycles_long.py::test_star_cycle_with_exact_tracker_ties: the tangents of
    // the unit circle at rational points (rational unit directions, every quantity of the
    // star walk rational), each side starting exactly where the tracker's foot turns back
    // during its step; the tracker margins are exactly 0 (fractions), so the walk is
    // feasible with slack 0 (closed ends). Moving one side start by 1e-8 of the radius
    // makes it infeasible at the tracker.
    let tight: Vec<P2> = [
        [342250, -323750],
        [342250, 239575],
        [417250, 218750],
        [-115625, 401450],
        [-78440, 465830],
        [-417545, 13690],
        [-470936, 57498],
        [-130055, -397010],
        [-197000, -429350],
        [337625, -246050],
    ]
    .iter()
    .map(|q: &[i64; 2]| [q[0] as f64, q[1] as f64])
    .collect();
    let shorter: Vec<P2> = [
        [136900000000, -129500000000],
        [136900000000, 95830000000],
        [166899998705, 87500000444],
        [-46250000000, 160580000000],
        [-31376000000, 186332000000],
        [-167018000000, 5476000000],
        [-188374400000, 22999200000],
        [-52022000000, -158804000000],
        [-78800000000, -171740000000],
        [135050000000, -98420000000],
    ]
    .iter()
    .map(|q: &[i64; 2]| [q[0] as f64, q[1] as f64])
    .collect();
    let walk = [0usize, 6, 2, 8, 4];
    let p = Polygon::new(&tight).unwrap();
    let WalkCheck::Feasible(c) = check_walk(&p, &walk).unwrap() else {
        panic!("the tight star walk is feasible (closed ends)")
    };
    assert_eq!(c.slack.min_margin, 0.0);
    assert_eq!(c.slack.value, 0.0);
    check_certificate(&p, &c);
    let cycles = find_robust_cycles(&p, 9).unwrap();
    assert_eq!(cycles.len(), 1);
    assert_eq!(cycles[0].edges, walk.to_vec());
    let a = analyze(&p, &AnalysisOptions::default()).unwrap();
    assert_eq!(a.verdict, Verdict::Rotatable);
    let q = Polygon::new(&shorter).unwrap();
    assert_eq!(
        check_walk(&q, &walk).unwrap(),
        WalkCheck::Infeasible(WalkFailure::Tracker)
    );
    assert!(find_robust_cycles(&q, 9).unwrap().is_empty());
    let a = analyze(&q, &AnalysisOptions::default()).unwrap();
    assert_eq!(a.verdict, Verdict::NotRotatable);
}

#[test]
fn small_budgets_never_prove_a_rotatable_polygon_not_rotatable() {
    let mut reasons = std::collections::BTreeSet::new();
    for case in fixture() {
        let p = Polygon::new(&case.vertices).unwrap();
        for budget in [0u64, 1, 2, 3, 5, 8, 13, 30, 100] {
            for max_length in [5usize, 9] {
                let a = analyze(
                    &p,
                    &AnalysisOptions {
                        max_length,
                        budget: Some(budget),
                    },
                )
                .unwrap();
                assert_ne!(a.verdict, Verdict::NotRotatable, "{} {budget}", case.name);
                reasons.insert(a.reason.code());
                if let Some(c) = &a.cycle {
                    check_certificate(&p, c);
                    assert!(c.len() <= max_length);
                }
            }
        }
    }
    assert!(reasons.contains("budget_exhausted") && reasons.contains("cycle_found"));
}
