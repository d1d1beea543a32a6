//! The verdict and its reasons (SPEC 6 "Verdict") on simple cases, and its cost on large
//! random convex polygons.
#![allow(clippy::needless_range_loop)]

use fingertrack_core::analysis::{analyze, AnalysisOptions, Reason, Verdict};
use fingertrack_core::cycle::{check_walk, search_cycles, SearchOptions, WalkCheck};
use fingertrack_core::random::random_convex_polygon;
use fingertrack_core::{Error, Polygon};
use std::f64::consts::PI;

fn verdict(v: &[[f64; 2]]) -> fingertrack_core::analysis::Analysis {
    analyze(&Polygon::new(v).unwrap(), &AnalysisOptions::default()).unwrap()
}

const TV4: [[f64; 2]; 6] = [
    [12.0, 0.0],
    [102.0, 0.0],
    [108.0, 15.0],
    [48.0, 90.0],
    [36.0, 90.0],
    [4.0, 10.0],
];

#[test]
fn square_has_no_strict_pairs() {
    let a = verdict(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    assert_eq!(
        (a.verdict, a.reason),
        (Verdict::NotRotatable, Reason::NoStrictPairs)
    );
    assert!(a.cycle.is_none());
    assert_eq!((a.n_pairs, a.n_nodes, a.n_arcs), (0, 0, 0));
}

#[test]
fn triangles() {
    let acute = verdict(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]);
    assert_eq!(
        (acute.verdict, acute.reason),
        (Verdict::Rotatable, Reason::CycleFound)
    );
    let c = acute.cycle.unwrap();
    assert_eq!(c.edges, vec![0, 2, 1]);
    assert!((c.rotation_per_lap - PI).abs() < 1e-12);
    // obtuse: the pair at the obtuse vertex is not strict, the other two cannot close
    let obtuse = verdict(&[[0.0, 0.0], [6.0, 0.0], [-1.0, 2.0]]);
    assert_eq!(
        (obtuse.verdict, obtuse.reason),
        (Verdict::NotRotatable, Reason::AcyclicStepGraph)
    );
    assert_eq!(obtuse.n_pairs, 2);
    // right: theta = pi/2 is not a strict pair
    let right = verdict(&[[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]]);
    assert_eq!(
        (right.verdict, right.reason),
        (Verdict::NotRotatable, Reason::AcyclicStepGraph)
    );
}

#[test]
fn tv4_is_rotatable_and_budget_stops_the_search() {
    let a = verdict(&TV4);
    assert_eq!(a.verdict, Verdict::Rotatable);
    assert_eq!(a.cycle.as_ref().unwrap().edges, vec![0, 4, 2]);
    assert_eq!((a.n_pairs, a.n_nodes, a.n_arcs), (3, 6, 6));
    assert!(a.cost.expansions > 0);
    let p = Polygon::new(&TV4).unwrap();
    let b = analyze(
        &p,
        &AnalysisOptions {
            max_length: 9,
            budget: Some(1),
        },
    )
    .unwrap();
    assert_eq!(
        (b.verdict, b.reason),
        (Verdict::Unknown, Reason::BudgetExhausted { budget: 1 })
    );
    assert!(b.cycle.is_none());
    // too short a bound: nothing found, nothing proven
    let s = analyze(
        &p,
        &AnalysisOptions {
            max_length: 2,
            budget: None,
        },
    )
    .unwrap();
    assert_eq!(
        (s.verdict, s.reason),
        (Verdict::Unknown, Reason::SearchBound { max_length: 2 })
    );
    assert!(matches!(
        analyze(
            &p,
            &AnalysisOptions {
                max_length: 65,
                budget: None
            }
        ),
        Err(Error::InvalidInput(_))
    ));
}

#[test]
fn regular_hexagon_is_not_rotatable() {
    // The exact regular hexagon: the pairs (i, i+2) have theta = 60 degrees and
    // I = [a / cos, b] = [2s, 2s] (s the side), while the including triangle's tangent length
    // is 1.5 s: no 3-cycle. In binary floats the ties break either way and the nearly
    // parallel opposite edges pair with far apexes; the verdict is a proof in every case.
    for phase in [0.0, 0.3] {
        let v: Vec<[f64; 2]> = (0..6)
            .map(|k| {
                let t = phase + PI / 3.0 * k as f64;
                [t.cos(), t.sin()]
            })
            .collect();
        let a = verdict(&v);
        assert_eq!(a.verdict, Verdict::NotRotatable, "{:?}", a.reason);
    }
    // an integer hexagon with the same combinatorics
    let a = verdict(&[
        [2.0, 0.0],
        [1.0, 2.0],
        [-1.0, 2.0],
        [-2.0, 0.0],
        [-1.0, -2.0],
        [1.0, -2.0],
    ]);
    assert_eq!(a.verdict, Verdict::NotRotatable);
}

#[test]
fn thin_rectangles_with_cut_corners() {
    // 45-degree cuts: every pair is right-angled or parallel
    let a = verdict(&[
        [1.0, 0.0],
        [99.0, 0.0],
        [100.0, 1.0],
        [100.0, 9.0],
        [99.0, 10.0],
        [1.0, 10.0],
        [0.0, 9.0],
        [0.0, 1.0],
    ]);
    assert_eq!(
        (a.verdict, a.reason),
        (Verdict::NotRotatable, Reason::NoStrictPairs)
    );
    // steeper cuts pair a long side with the far cut (theta = 53 degrees), but no two such
    // steps continue each other
    let b = verdict(&[
        [3.0, 0.0],
        [97.0, 0.0],
        [100.0, 4.0],
        [100.0, 6.0],
        [97.0, 10.0],
        [3.0, 10.0],
        [0.0, 6.0],
        [0.0, 4.0],
    ]);
    assert_eq!(
        (b.verdict, b.reason),
        (Verdict::NotRotatable, Reason::AcyclicStepGraph)
    );
    assert_eq!(b.n_pairs, 4);
}

#[test]
fn fixed_point_proofs() {
    // the regular pentagon: a cyclic step graph (the star), but the tracker condition
    // empties the fixed point
    let v: Vec<[f64; 2]> = (0..5)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / 5.0;
            [t.cos(), t.sin()]
        })
        .collect();
    let a = verdict(&v);
    assert_eq!(
        (a.verdict, a.reason),
        (Verdict::NotRotatable, Reason::EmptyFixedPoint)
    );
    assert_eq!(a.cost.n_cyclic_nodes, 10);
    // SPEC 5's decimal quadrilateral: the only candidate fails by 3.7e-16 (exact proof)
    let d = verdict(&[[4.5, 0.0], [15.0, 0.0], [7.5, 10.0], [2.7, 3.6]]);
    assert_eq!(
        (d.verdict, d.reason),
        (Verdict::NotRotatable, Reason::EmptyFixedPoint)
    );
    // its integer version rotates with slack exactly 0
    let q = verdict(&[[45.0, 0.0], [150.0, 0.0], [75.0, 100.0], [27.0, 36.0]]);
    assert_eq!(q.verdict, Verdict::Rotatable);
    assert_eq!(q.cycle.unwrap().slack.value, 0.0);
}

#[test]
fn verdicts_are_consistent_with_certificates_and_proofs() {
    // Rotatable: the certificate is a feasible walk; NotRotatable: no feasible closed walk of
    // length up to 6 exists among the strict-pair sequences (brute force)
    let mut seed = 17u64;
    let mut next = |m: u64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) % m
    };
    let mut counts = [0usize; 3];
    for _ in 0..600 {
        let n = 3 + next(5) as usize;
        let v: Vec<[f64; 2]> = (0..n)
            .map(|_| [next(41) as f64 - 20.0, next(41) as f64 - 20.0])
            .collect();
        let Ok(p) = Polygon::new(&v) else { continue };
        let a = analyze(&p, &AnalysisOptions::default()).unwrap();
        assert_eq!(a.reason.verdict(), a.verdict);
        counts[a.verdict.code() as usize] += 1;
        match a.verdict {
            Verdict::Rotatable => {
                let c = a.cycle.unwrap();
                assert!(check_walk(&p, &c.edges).unwrap().is_feasible());
            }
            Verdict::NotRotatable => {
                assert!(a.cycle.is_none());
                for i in 0..p.n() {
                    for j in 0..p.n() {
                        for k in 0..p.n() {
                            if i != j && j != k && k != i {
                                assert!(!matches!(
                                    check_walk(&p, &[i, j, k]).unwrap(),
                                    WalkCheck::Feasible(_)
                                ));
                            }
                        }
                    }
                }
            }
            Verdict::Unknown => assert!(a.cycle.is_none()),
        }
    }
    assert!(counts[0] > 100 && counts[1] > 10, "{counts:?}");
}

#[test]
fn reasons_have_codes_and_sentences() {
    let all = [
        Reason::CycleFound,
        Reason::NoStrictPairs,
        Reason::AcyclicStepGraph,
        Reason::EmptyFixedPoint,
        Reason::SearchBound { max_length: 9 },
        Reason::BudgetExhausted { budget: 5 },
        Reason::ExactBudgetExhausted,
    ];
    let mut codes: Vec<&str> = all.iter().map(|r| r.code()).collect();
    codes.sort();
    codes.dedup();
    assert_eq!(codes.len(), all.len());
    for r in &all {
        assert!(r.sentence().len() > 20);
        assert!(r.to_string().starts_with(r.code()));
    }
    assert!(Reason::SearchBound { max_length: 7 }
        .sentence()
        .contains("at most 7"));
    assert_eq!(Verdict::Rotatable.as_str(), "rotatable");
    assert_eq!(Verdict::Unknown.code(), 2);
}

#[test]
fn exact_budget_zero_never_guesses() {
    // decimal TV4 needs exact comparisons (nearly parallel pairs); with no exact work at all
    // the search may leave walks undecided but never reports an unproven cycle or proof
    let d = Polygon::new(&[
        [0.6, 0.0],
        [5.1, 0.0],
        [5.4, 0.75],
        [2.4, 4.5],
        [1.8, 4.5],
        [0.2, 0.5],
    ])
    .unwrap();
    let s = search_cycles(
        &d,
        &SearchOptions {
            exact_budget: 0,
            ..SearchOptions::default()
        },
    )
    .unwrap();
    assert!(s.stats.exact_undecided > 0);
    for c in &s.cycles {
        assert!(check_walk(&d, &c.edges).unwrap().is_feasible());
    }
    assert_eq!(s.cycles[0].edges, vec![0, 4, 2]);
}

#[test]
fn large_random_convex_polygons_finish_quickly() {
    for seed in 0..3u64 {
        let v = random_convex_polygon(10_000, seed).unwrap();
        let p = Polygon::new(&v).unwrap();
        let t = std::time::Instant::now();
        let a = analyze(&p, &AnalysisOptions::default()).unwrap();
        // generous: the debug build on a loaded machine
        assert!(t.elapsed().as_secs_f64() < 30.0);
        assert_eq!(a.reason.verdict(), a.verdict);
        assert!(a.n_nodes == 2 * a.n_pairs);
        if a.verdict == Verdict::Rotatable {
            assert!(check_walk(&p, &a.cycle.unwrap().edges)
                .unwrap()
                .is_feasible());
        }
    }
}

#[test]
fn verdicts_and_certificates_are_scale_invariant() {
    // SPEC 8: coordinates from 1e-300 to 1e300 work; powers of two scale exactly, decimal
    // factors round (then the "parallel" cut edges pair with far apexes, as in decimal TV4)
    for s in [
        2f64.powi(-1000),
        1e-300,
        1e-160,
        2f64.powi(-40),
        1e20,
        1e160,
        1e300,
        2f64.powi(1000),
    ] {
        let v: Vec<[f64; 2]> = TV4.iter().map(|q| [q[0] * s, q[1] * s]).collect();
        let p = Polygon::new(&v).unwrap();
        let a = analyze(&p, &AnalysisOptions::default()).unwrap();
        assert_eq!(a.verdict, Verdict::Rotatable, "scale {s:e}");
        let c = a.cycle.unwrap();
        assert_eq!(c.edges, vec![0, 4, 2], "scale {s:e}");
        let want = [70.17959430298345, 49.820405697016554, 57.882890445673524];
        for k in 0..3 {
            assert!(
                (c.landing_distances[k] / s - want[k]).abs() < 1e-9 * want[k],
                "scale {s:e}: {}",
                c.landing_distances[k] / s
            );
        }
        assert!((c.rotation_per_lap - PI).abs() < 1e-12);
        assert!((c.slack.min_margin / s - 17.50941685420953).abs() < 1e-9 * 17.5);
    }
}

#[test]
fn step_angles_stay_in_the_open_range_at_a_subnormal_vertex() {
    // exact area 2^-1075: angles 5e-324 (at (0, 1)), just below pi/2 (at (5e-324, 0)) and
    // exactly pi/2 (not a strict pair)
    let p = Polygon::new(&[[0.0, 1.0], [5e-324, 0.0], [0.0, 0.0]]).unwrap();
    let g = fingertrack_core::cycle::step_graph(&p).unwrap();
    assert_eq!(g.nodes.len(), 4);
    for n in &g.nodes {
        assert!(n.theta > 0.0 && n.theta < PI / 2.0, "{n:?}");
    }
    let a = analyze(&p, &AnalysisOptions::default()).unwrap();
    assert_eq!(a.verdict, Verdict::NotRotatable); // a right triangle
}

#[test]
fn extreme_scales_keep_the_slack_and_every_length() {
    // analysed on the exactly rescaled copy: the slack ratio, the step graph's numbers and
    // the certificate's lengths are those of scale 1 times the scale (to rounding)
    let base = |s: f64| -> Vec<[f64; 2]> { TV4.iter().map(|q| [q[0] * s, q[1] * s]).collect() };
    let one = analyze(
        &Polygon::new(&base(1.0)).unwrap(),
        &AnalysisOptions::default(),
    )
    .unwrap();
    let c1 = one.cycle.unwrap();
    let g1 = fingertrack_core::cycle::step_graph(&Polygon::new(&base(1.0)).unwrap()).unwrap();
    for e in [-1060, -1000, -540, -320, 301, 900, 1000] {
        let s = fingertrack_core::analysis::scale_pow2(1.0, e);
        // relative 1e-12, plus the rounding of a subnormal output (2^-1075 at scale 2^e)
        let sub = fingertrack_core::analysis::scale_pow2(1.0, -1075 - e);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + sub;
        let p = Polygon::new(&base(s)).unwrap();
        assert!(!p.is_well_scaled());
        let (q, k) = fingertrack_core::analysis::rescaled(&p).unwrap();
        assert!(q.is_well_scaled(), "2^{e}");
        assert_eq!(k, -e - 6); // the largest coordinate is 108 = 1.69 * 2^6
        let a = analyze(&p, &AnalysisOptions::default()).unwrap();
        assert_eq!(
            (a.verdict, a.n_pairs, a.n_arcs),
            (one.verdict, one.n_pairs, one.n_arcs)
        );
        let c = a.cycle.unwrap();
        assert_eq!(
            (c.edges.clone(), c.direction),
            (c1.edges.clone(), c1.direction)
        );
        assert!(
            close(c.slack.value, c1.slack.value),
            "2^{e}: {}",
            c.slack.value
        );
        let un = |x: f64| fingertrack_core::analysis::scale_pow2(x, -e);
        for m in 0..3 {
            assert!(
                close(un(c.landing_distances[m]), c1.landing_distances[m]),
                "2^{e}"
            );
            assert!(
                close(un(c.grip_centres[m].x), c1.grip_centres[m].x),
                "2^{e}"
            );
            assert!(close(un(c.apexes[m].y), c1.apexes[m].y), "2^{e}");
            assert!(close(
                un(c.slack.steps[m].fixed_upper),
                c1.slack.steps[m].fixed_upper
            ));
        }
        assert!(close(un(c.slack.min_margin), c1.slack.min_margin), "2^{e}");
        let g = fingertrack_core::cycle::step_graph(&p).unwrap();
        assert_eq!(g.arcs.len(), g1.arcs.len());
        for (n, n1) in g.nodes.iter().zip(&g1.nodes) {
            assert_eq!(n.edges, n1.edges);
            assert!(close(n.theta, n1.theta));
            assert!(close(un(n.rho_interval.1), n1.rho_interval.1), "2^{e}");
        }
    }
    let _ = &g1;
    // a subnormal polygon is scaled up exactly
    let tiny = Polygon::new(&[[0.0, 0.0], [6e-322, 0.0], [2e-322, 5e-322]]).unwrap();
    let (q, _) = fingertrack_core::analysis::rescaled(&tiny).unwrap();
    assert!(q.is_well_scaled());
    // magnitudes spanning more than the normal range from 1: the smallest is kept normal
    // (1e-300 = 1.19 * 2^-997 -> 2^-1022), the largest comes as close to 1 as that allows
    let wide = Polygon::new(&[[0.0, 0.0], [1e300, 0.0], [1e-300, 1e300]]).unwrap();
    let (q, k) = fingertrack_core::analysis::rescaled(&wide).unwrap();
    assert_eq!(k, -25);
    assert_eq!(q.vertices()[2].x, 1e-300 / 2f64.powi(25));
    // the junk suite's triangle (1.7e308 and 2.3e-107): its certificate is finite
    let junk = Polygon::new(&[
        [6.86707959e16, 1.98141727e291],
        [1.7e308, 0.0],
        [0.0, 2.32898657e-107],
    ])
    .unwrap();
    let a = analyze(&junk, &AnalysisOptions::default()).unwrap();
    let c = a.cycle.unwrap();
    for s in &c.schedule {
        for q in [
            s.fixed[0].point,
            s.fixed[1].point,
            s.tracker.point,
            s.place.point,
        ] {
            assert!(!q.x.is_nan() && !q.y.is_nan(), "{c:?}");
        }
    }
    assert!(c
        .grip_centres
        .iter()
        .all(|g| g.x.is_finite() && g.y.is_finite()));
}
