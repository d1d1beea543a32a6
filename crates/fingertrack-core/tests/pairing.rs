//! Pairing graphs (SPEC 5) against an exact brute force over all pairs with the per-pair
//! predicates of `wedge` (Def 3.3, the strict rule), on random convex polygons, tie-rich small
//! lattice polygons, non-convex polygons and the adversarial families; worked vectors TV4 and
//! TV5; invariance under exact relabellings and transforms; Lemma 3.3's observations.

use fingertrack_core::pairing::{
    literal_pairs_all, literal_pairs_convex, pairing_graph, strict_pairs, Method, Pair,
    PairingOptions, Rule,
};
use fingertrack_core::random::{
    arc_over_long_edge, pizza_slice, random_convex_polygon, SplitMix64,
};
use fingertrack_core::wedge::{literal_pairable, strict_pairable};
use fingertrack_core::{Error, Polygon};

type Pairs = Vec<(usize, usize)>;

fn brute_literal(p: &Polygon) -> Pairs {
    let n = p.n();
    let mut out = vec![];
    for i in 0..n {
        for j in i + 1..n {
            if literal_pairable(p, i, j) {
                out.push((i, j));
            }
        }
    }
    out
}

fn brute_strict(p: &Polygon) -> Pairs {
    let n = p.n();
    let mut out = vec![];
    for i in 0..n {
        for j in i + 1..n {
            if strict_pairable(p, i, j) {
                out.push((i, j));
            }
        }
    }
    out
}

fn graph(p: &Polygon, rule: Rule, method: Method) -> Result<Vec<Pair>, Error> {
    pairing_graph(
        p,
        &PairingOptions {
            rule,
            method,
            ..Default::default()
        },
    )
}

fn ij(g: &[Pair]) -> Pairs {
    g.iter().map(|p| (p.i, p.j)).collect()
}

/// Every method and rule against the brute force; returns the literal pairs.
fn check_all_methods(p: &Polygon, brute: bool) -> Pairs {
    let lit_all = literal_pairs_all(p);
    let strict_all = ij(&graph(p, Rule::Strict, Method::AllPairs).unwrap());
    if p.is_convex() {
        let lit_bs = literal_pairs_convex(p).unwrap();
        assert_eq!(lit_bs, lit_all, "literal: binary search vs all pairs");
        let strict_bs = ij(&graph(p, Rule::Strict, Method::BinarySearch).unwrap());
        assert_eq!(strict_bs, strict_all, "strict: binary search vs all pairs");
    } else {
        assert!(matches!(
            literal_pairs_convex(p),
            Err(Error::NotConvex { .. })
        ));
    }
    assert_eq!(strict_pairs(p).unwrap(), strict_all);
    assert_eq!(ij(&graph(p, Rule::Literal, Method::Auto).unwrap()), lit_all);
    if brute {
        assert_eq!(lit_all, brute_literal(p), "literal vs brute force");
        assert_eq!(strict_all, brute_strict(p), "strict vs brute force");
    }
    // every strict pair is a literal pair
    assert!(strict_all.iter().all(|x| lit_all.binary_search(x).is_ok()));
    lit_all
}

/// Convex hull (exact integer arithmetic) of small lattice points: many right angles,
/// parallel edges and exits exactly at vertices.
fn lattice_hull(pts: &[(i64, i64)]) -> Vec<[f64; 2]> {
    fingertrack_core::random::lattice_hull(pts)
        .iter()
        .map(|&(x, y)| [x as f64, y as f64])
        .collect()
}

#[test]
fn random_convex_polygons_equal_brute_force() {
    let mut count = 0;
    for seed in 0..1500u64 {
        let n = 3 + (seed as usize * 7) % 22;
        let p = Polygon::new(&random_convex_polygon(n, seed).unwrap()).unwrap();
        check_all_methods(&p, true);
        count += 1;
    }
    for (n, seed) in [(100usize, 1u64), (150, 2), (200, 3)] {
        let p = Polygon::new(&random_convex_polygon(n, seed).unwrap()).unwrap();
        check_all_methods(&p, true);
        count += 1;
    }
    for seed in 0..20u64 {
        let p = Polygon::new(&random_convex_polygon(2000, seed).unwrap()).unwrap();
        check_all_methods(&p, false);
        count += 1;
    }
    assert_eq!(count, 1523);
}

#[test]
fn small_lattice_polygons_with_ties_equal_brute_force() {
    let mut r = SplitMix64::new(99);
    let mut checked = 0;
    let mut with_parallel = 0;
    while checked < 2500 {
        let side = 2 + r.below(9) as i64;
        let k = 3 + r.below(12) as usize;
        let pts: Vec<(i64, i64)> = (0..k)
            .map(|_| {
                (
                    r.below(side as u64 + 1) as i64,
                    r.below(side as u64 + 1) as i64,
                )
            })
            .collect();
        let hull = lattice_hull(&pts);
        if hull.len() < 3 {
            continue;
        }
        let p = Polygon::new(&hull).unwrap();
        assert!(p.is_convex());
        let lit = check_all_methods(&p, true);
        if lit
            .iter()
            .any(|&(i, j)| Pair::of(&p, i, j).unwrap().parallel)
        {
            with_parallel += 1;
        }
        checked += 1;
    }
    assert!(with_parallel > 500, "{with_parallel}");
}

#[test]
fn decimal_and_extreme_scale_polygons_equal_brute_force() {
    let mut r = SplitMix64::new(5);
    for seed in 0..320u64 {
        let n = 3 + (seed as usize) % 12;
        let v = random_convex_polygon(n, seed).unwrap();
        // decimals (x * 0.1 is not exact in binary) and large and small magnitudes (kept
        // within 2^+-400, where the orient2d behind `predicates::orient` is exact); at 1e+-90
        // the degree-8 and degree-10 filters overflow or underflow and the exact rational
        // fallbacks decide (slow in debug builds: few of those)
        let scale = if seed % 40 == 0 {
            [1e-90, 1e90][(seed / 40 % 2) as usize]
        } else {
            [0.1, 1e-20, 1e20, 3.7e-7][r.below(4) as usize]
        };
        let w: Vec<[f64; 2]> = v.iter().map(|q| [q[0] * scale, q[1] * scale]).collect();
        let Ok(p) = Polygon::new(&w) else { continue };
        check_all_methods(&p, true);
    }
}

/// A random star-shaped polygon with integer vertices (usually non-convex).
fn star_polygon(r: &mut SplitMix64, n: usize) -> Option<Polygon> {
    let mut angles: Vec<f64> = (0..n).map(|_| r.below(1 << 20) as f64).collect();
    angles.sort_by(f64::total_cmp);
    let v: Vec<[f64; 2]> = angles
        .iter()
        .map(|&a| {
            let t = a / (1 << 20) as f64 * std::f64::consts::TAU;
            let rad = 20.0 + r.below(80) as f64;
            [(rad * t.cos()).round(), (rad * t.sin()).round()]
        })
        .collect();
    Polygon::new(&v).ok()
}

#[test]
fn non_convex_polygons_equal_brute_force() {
    let mut r = SplitMix64::new(17);
    let mut nonconvex = 0;
    let mut tries = 0;
    while nonconvex < 600 && tries < 10_000 {
        tries += 1;
        let n = 4 + r.below(20) as usize;
        let Some(p) = star_polygon(&mut r, n) else {
            continue;
        };
        if p.is_convex() {
            continue;
        }
        check_all_methods(&p, true);
        assert!(matches!(
            graph(&p, Rule::Strict, Method::BinarySearch),
            Err(Error::NotConvex { .. })
        ));
        nonconvex += 1;
    }
    assert_eq!(nonconvex, 600);
}

#[test]
fn adversarial_families_equal_brute_force_and_stay_linear() {
    for n in [3usize, 4, 5, 8, 33, 120, 301] {
        let arc = Polygon::new(&arc_over_long_edge(n).unwrap()).unwrap();
        let lit = check_all_methods(&arc, true);
        // the long edge 0 pairs with every arc edge
        assert_eq!(lit.iter().filter(|x| x.0 == 0).count(), n - 1);
        if n >= 4 {
            let pizza = Polygon::new(&pizza_slice(n).unwrap()).unwrap();
            check_all_methods(&pizza, true);
        }
    }
    for n in [1000usize, 2500] {
        let arc = Polygon::new(&arc_over_long_edge(n).unwrap()).unwrap();
        let lit = check_all_methods(&arc, false);
        assert!(lit.len() <= 3 * n);
        let pizza = Polygon::new(&pizza_slice(n).unwrap()).unwrap();
        let lit = check_all_methods(&pizza, false);
        assert!(lit.len() <= 3 * n, "{} pairs for n = {n}", lit.len());
    }
}

/// The pizza slice's defining property: every crust edge's band holds every tip edge, so
/// the crust edges' band ranges together hold about n^2/4 (edge, edge) incidences.
#[test]
fn pizza_slice_bands_hold_the_tip() {
    let n = 400;
    let p = Polygon::new(&pizza_slice(n).unwrap()).unwrap();
    let v = p.vertices();
    // band incidences counted by brute force: e_j meets the band of e_i
    let in_band = |i: usize, j: usize| {
        let (a, b) = p.edge(i);
        let (c, d) = p.edge(j);
        let val = |x: &fingertrack_core::geometry::Point| {
            use fingertrack_core::predicates::dot_sign;
            (dot_sign(a, b, a, x), dot_sign(a, b, b, x))
        };
        let (c0, c1) = val(c);
        let (d0, d1) = val(d);
        (c0 >= 0 || d0 >= 0) && (c1 <= 0 || d1 <= 0)
    };
    let mut incidences = 0usize;
    for i in 0..n {
        for j in 0..n {
            if i != j && in_band(i, j) {
                incidences += 1;
            }
        }
    }
    assert!(incidences >= n * n / 4 - n, "{incidences}");
    assert!(literal_pairs_convex(&p).unwrap().len() <= 3 * n);
    assert_eq!(v.len(), n);
}

#[test]
fn spec_example_pair_touching_at_endpoints() {
    // P = (0,0),(1,0),(2,1),(1,3): e0 = (0,0)-(1,0), e2 = (2,1)-(1,3); the projection of e2 on
    // line(e0) is [1, 2], meeting e0 = [0, 1] only at x = 1; e0 projects onto e2's line at
    // its endpoint (2,1) only
    let p = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 3.0]]).unwrap();
    let lit = check_all_methods(&p, true);
    assert!(lit.contains(&(0, 2)));
    assert_eq!(lit, vec![(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]);
}

fn vectors() -> serde_json::Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/fixtures/test_vectors.json"
    );
    let text = std::fs::read_to_string(path).expect("tests/fixtures/test_vectors.json");
    serde_json::from_str(&text).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + b.abs())
}

fn pair_of(v: &serde_json::Value) -> (f64, f64) {
    (v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

#[test]
fn tv4_integer_hexagon_pairs_and_intervals() {
    let tv = &vectors()["TV4_hexagon_integer"];
    let verts: Vec<[f64; 2]> = tv["vertices_ccw"]
        .as_array()
        .unwrap()
        .iter()
        .map(|q| [q[0].as_f64().unwrap(), q[1].as_f64().unwrap()])
        .collect();
    let p = Polygon::new(&verts).unwrap();
    let lit = graph(&p, Rule::Literal, Method::Auto).unwrap();
    let strict = graph(&p, Rule::Strict, Method::Auto).unwrap();
    assert_eq!(ij(&strict), vec![(0, 2), (0, 4), (2, 4)]);
    let mut seen = 0;
    for want in tv["pairs"].as_array().unwrap() {
        let (i, j) = (
            want["i"].as_u64().unwrap() as usize,
            want["j"].as_u64().unwrap() as usize,
        );
        let got = Pair::of(&p, i, j).unwrap();
        assert_eq!(got.adjacent, want["adjacent"].as_bool().unwrap());
        assert_eq!(got.parallel, want["parallel"].as_bool().unwrap());
        let literal = want["literal_Def33"].as_bool().unwrap();
        assert_eq!(
            lit.iter().any(|x| (x.i, x.j) == (i, j)),
            literal,
            "({i},{j})"
        );
        if let Some(apex) = want.get("apex") {
            let (x, y) = pair_of(apex);
            let a = got.apex.unwrap();
            assert!(close(a.x, x) && close(a.y, y), "apex ({i},{j})");
            assert!(close(got.theta.unwrap(), want["theta"].as_f64().unwrap()));
            let (ai, bi) = got.range_i.unwrap();
            let (aj, bj) = got.range_j.unwrap();
            assert!(
                close(ai, want["a_i"].as_f64().unwrap())
                    && close(bi, want["b_i"].as_f64().unwrap())
            );
            assert!(
                close(aj, want["a_j"].as_f64().unwrap())
                    && close(bj, want["b_j"].as_f64().unwrap())
            );
        } else {
            assert!(got.apex.is_none() && got.theta.is_none());
        }
        match want["rho_interval"].as_array() {
            Some(_) => {
                let (lo, hi) = pair_of(&want["rho_interval"]);
                let (glo, ghi) = got.rho_interval.unwrap();
                assert!(close(glo, lo) && close(ghi, hi), "rho ({i},{j})");
                let (llo, lhi) = pair_of(&want["perp_length_interval"]);
                let (gl, gh) = got.length_interval.unwrap();
                assert!(close(gl, llo) && close(gh, lhi), "length ({i},{j})");
                assert!(got.strict);
                let s = strict.iter().find(|x| (x.i, x.j) == (i, j)).unwrap();
                assert_eq!(s, &got);
            }
            None => assert!(got.rho_interval.is_none() && !got.strict),
        }
        seen += 1;
    }
    assert_eq!(seen, 15);
    // restricted (Def 3.6): the parallel pairs {0,3}, {1,4}, {2,5} go
    let restricted = pairing_graph(
        &p,
        &PairingOptions {
            rule: Rule::Literal,
            restricted: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(restricted.len(), lit.len() - 3);
    assert!(restricted.iter().all(|x| !x.parallel));
}

#[test]
fn tv5_literal_but_not_strict() {
    let tv = &vectors()["TV5_prop32_counterexample"];
    let verts: Vec<[f64; 2]> = tv["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|q| [q[0].as_f64().unwrap(), q[1].as_f64().unwrap()])
        .collect();
    let p = Polygon::new(&verts).unwrap();
    let lit = graph(&p, Rule::Literal, Method::Auto).unwrap();
    let e = lit.iter().find(|x| (x.i, x.j) == (0, 2)).unwrap();
    assert!(!e.strict && e.rho_interval.is_none());
    assert!(close(e.theta.unwrap(), tv["theta"].as_f64().unwrap()));
    let strict = ij(&graph(&p, Rule::Strict, Method::Auto).unwrap());
    assert!(!strict.contains(&(0, 2)));
    check_all_methods(&p, true);
}

fn relabel(pairs: &Pairs, map: impl Fn(usize) -> usize) -> Pairs {
    let mut out: Pairs = pairs
        .iter()
        .map(|&(i, j)| {
            let (a, b) = (map(i), map(j));
            (a.min(b), a.max(b))
        })
        .collect();
    out.sort_unstable();
    out
}

#[test]
fn invariant_under_exact_relabelling_and_transforms() {
    for seed in 0..60u64 {
        let n = 3 + (seed as usize % 30);
        let v = if seed % 3 == 0 {
            arc_over_long_edge(n).unwrap()
        } else {
            random_convex_polygon(n, seed).unwrap()
        };
        let p = Polygon::new(&v).unwrap();
        let lit = literal_pairs_convex(&p).unwrap();
        let strict = strict_pairs(&p).unwrap();
        let base = graph(&p, Rule::Literal, Method::Auto).unwrap();
        // cyclic relabelling: w_k = v_{k+s}, edge k of w is edge k+s of v
        let s = 1 + seed as usize % (n - 1);
        let w: Vec<[f64; 2]> = (0..n).map(|k| v[(k + s) % n]).collect();
        let q = Polygon::new(&w).unwrap();
        assert_eq!(
            relabel(&literal_pairs_convex(&q).unwrap(), |e| (e + s) % n),
            lit
        );
        assert_eq!(relabel(&strict_pairs(&q).unwrap(), |e| (e + s) % n), strict);
        // exact transforms: integer translation, scaling by 2^k, quarter turn (x, y) -> (-y, x)
        let transforms: [&dyn Fn([f64; 2]) -> [f64; 2]; 5] = [
            &|c| [c[0] - 12345.0, c[1] + 678.0],
            &|c| [c[0] * 0.125, c[1] * 0.125],
            &|c| [c[0] * 2f64.powi(300), c[1] * 2f64.powi(300)],
            &|c| [c[0] * 2f64.powi(-300), c[1] * 2f64.powi(-300)],
            &|c| [-c[1], c[0]],
        ];
        for t in transforms {
            let w: Vec<[f64; 2]> = v.iter().map(|&c| t(c)).collect();
            let q = Polygon::new(&w).unwrap();
            assert_eq!(literal_pairs_convex(&q).unwrap(), lit);
            assert_eq!(strict_pairs(&q).unwrap(), strict);
            let g = graph(&q, Rule::Literal, Method::Auto).unwrap();
            for (a, b) in g.iter().zip(&base) {
                assert_eq!(
                    (a.i, a.j, a.strict, a.parallel),
                    (b.i, b.j, b.strict, b.parallel)
                );
                if let (Some(x), Some(y)) = (a.theta, b.theta) {
                    assert!((x - y).abs() < 1e-9, "theta {x} {y}");
                }
            }
        }
    }
}

#[test]
fn lemma_3_3_partner_counts() {
    // Lemma 3.3 (unproven, never violated in searches): at most 5 literal partners of greater
    // or equal length; report the largest numbers seen
    let mut max_longer = 0usize;
    let mut max_strict_longer = 0usize;
    let mut max_degree = 0usize;
    let mut max_ratio = 0f64;
    let mut check = |p: &Polygon| {
        let n = p.n();
        let lit = literal_pairs_convex(p).unwrap();
        let strict = strict_pairs(p).unwrap();
        let len: Vec<f64> = (0..n).map(|e| p.edge_length(e)).collect();
        let mut longer = vec![0usize; n];
        let mut strict_longer = vec![0usize; n];
        let mut degree = vec![0usize; n];
        for &(i, j) in &lit {
            degree[i] += 1;
            degree[j] += 1;
            if len[j] >= len[i] {
                longer[i] += 1;
            }
            if len[i] >= len[j] {
                longer[j] += 1;
            }
        }
        for &(i, j) in &strict {
            if len[j] >= len[i] {
                strict_longer[i] += 1;
            }
            if len[i] >= len[j] {
                strict_longer[j] += 1;
            }
        }
        max_longer = max_longer.max(*longer.iter().max().unwrap());
        max_strict_longer = max_strict_longer.max(*strict_longer.iter().max().unwrap());
        max_degree = max_degree.max(*degree.iter().max().unwrap());
        max_ratio = max_ratio.max(lit.len() as f64 / n as f64);
    };
    for seed in 0..400u64 {
        let n = 3 + (seed as usize * 13) % 300;
        check(&Polygon::new(&random_convex_polygon(n, seed).unwrap()).unwrap());
    }
    for n in [10usize, 100, 1000] {
        check(&Polygon::new(&arc_over_long_edge(n).unwrap()).unwrap());
        check(&Polygon::new(&pizza_slice(n).unwrap()).unwrap());
    }
    println!(
        "Lemma 3.3: max literal partners of >= length {max_longer}, strict {max_strict_longer}; \
         max literal degree {max_degree}; max literal pairs / n {max_ratio:.3}"
    );
    assert!(
        max_longer <= 5,
        "Lemma 3.3 observation violated: {max_longer}"
    );
    assert_eq!(max_degree, 999); // the arc's long edge (n = 1000) pairs with all others
}

#[test]
fn options_and_errors() {
    let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    for bad in [f64::NAN, -0.1, f64::INFINITY] {
        let opts = PairingOptions {
            min_theta: bad,
            ..Default::default()
        };
        assert!(matches!(
            pairing_graph(&t, &opts),
            Err(Error::InvalidInput(_))
        ));
    }
    // min_theta under the literal rule keeps the pair but clears `strict`
    let opts = PairingOptions {
        rule: Rule::Literal,
        min_theta: 1.0,
        ..Default::default()
    };
    let g = pairing_graph(&t, &opts).unwrap();
    assert_eq!(g.len(), 3);
    assert_eq!(g.iter().filter(|x| x.strict).count(), 2);
    assert!(g.iter().all(|x| x.strict == x.rho_interval.is_some()));
    // the strict graph is the literal graph filtered by `strict`, for any min_theta
    for min_theta in [0.0, 0.5, 1.0, 1.1, 1.2] {
        let lit = pairing_graph(
            &t,
            &PairingOptions {
                rule: Rule::Literal,
                min_theta,
                ..Default::default()
            },
        )
        .unwrap();
        let strict = pairing_graph(
            &t,
            &PairingOptions {
                min_theta,
                ..Default::default()
            },
        )
        .unwrap();
        let filtered: Vec<Pair> = lit.into_iter().filter(|x| x.strict).collect();
        assert_eq!(filtered, strict);
    }
    assert!(matches!(Pair::of(&t, 1, 1), Err(Error::InvalidInput(_))));
    assert!(matches!(Pair::of(&t, 0, 3), Err(Error::InvalidInput(_))));
    let l = Polygon::new(&[
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
    ])
    .unwrap();
    let e = graph(&l, Rule::Strict, Method::BinarySearch).unwrap_err();
    assert_eq!(
        e,
        Error::NotConvex {
            method: "binary_search".into()
        }
    );
    assert_eq!(Method::AllPairs.name(), "all_pairs");
    assert_eq!(Rule::default(), Rule::Strict);
}

#[test]
fn graph_records_match_pair_of() {
    for seed in 0..30u64 {
        let p = Polygon::new(&random_convex_polygon(5 + seed as usize, seed).unwrap()).unwrap();
        let g = graph(&p, Rule::Literal, Method::Auto).unwrap();
        for x in &g {
            assert_eq!(x, &Pair::of(&p, x.j, x.i).unwrap());
            if x.adjacent {
                let (a, b) = x.range_i.unwrap();
                assert_eq!(a, 0.0);
                assert_eq!(b, p.edge_length(x.i));
            }
            if let (Some((lo, hi)), Some(theta)) = (x.rho_interval, x.theta) {
                assert!(lo <= hi * (1.0 + 1e-12) && theta < std::f64::consts::FRAC_PI_2);
            }
        }
    }
}

/// The convex method's fast paths (static filters without magnitude checks on well-scaled
/// polygons, the two-evaluation near search, acute neighbours from rolling edge vectors)
/// against the exact brute force outside the well-scaled range too: scales 2^-1060
/// (subnormal differences), 2^-600, 2^-320, 2^320, 2^600, 2^900, and lattice hulls with many
/// ties at those scales.
#[test]
fn convex_fast_paths_equal_brute_force_at_extreme_scales() {
    let mut r = SplitMix64::new(17);
    let mut checked = 0;
    for (k, e) in [-1060i32, -600, -320, 320, 600, 900]
        .into_iter()
        .enumerate()
    {
        let s = 2f64.powi(e / 2) * 2f64.powi(e - e / 2);
        for seed in 0..12u64 {
            let v = if seed % 2 == 0 {
                random_convex_polygon(4 + seed as usize, seed + 100 * k as u64).unwrap()
            } else {
                let pts: Vec<(i64, i64)> = (0..10)
                    .map(|_| (r.below(6) as i64, r.below(6) as i64))
                    .collect();
                lattice_hull(&pts)
            };
            let w: Vec<[f64; 2]> = v.iter().map(|q| [q[0] * s, q[1] * s]).collect();
            let Ok(p) = Polygon::new(&w) else { continue };
            if !p.is_convex() {
                continue;
            }
            assert!(!p.is_well_scaled());
            assert_eq!(strict_pairs(&p).unwrap(), brute_strict(&p), "2^{e} {w:?}");
            assert_eq!(
                literal_pairs_convex(&p).unwrap(),
                brute_literal(&p),
                "2^{e}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 60, "{checked}");
}

/// Rotated regular polygons of even order (in exact geometry the perpendicular of every edge
/// at its start meets a vertex, so f64 input has a near-tie at every edge: the certified
/// window and walks of the convex method must hand those to the exact searches), rotated
/// rectangles and octagons (right angles), and random polygons in inexact decimals with the
/// vertex order rotated (windows across index n): the strict and literal pairs equal the
/// exact brute force.
#[test]
fn near_ties_and_rotations_equal_brute_force() {
    let mut polys: Vec<Vec<[f64; 2]>> = vec![];
    for (k, n) in [8usize, 12, 16, 30, 64, 100, 256, 400]
        .into_iter()
        .enumerate()
    {
        for rot in 0..3 {
            let phi0 = 0.1 * rot as f64 + 0.013 * k as f64;
            let rad = [1.0, 3.7, 1e5][rot];
            polys.push(
                (0..n)
                    .map(|t| {
                        let a = phi0 + t as f64 * std::f64::consts::TAU / n as f64;
                        [rad * a.cos() + 0.25, rad * a.sin() - 0.5]
                    })
                    .collect(),
            );
        }
    }
    for k in 0..60 {
        let phi = 0.001 + k as f64 * 0.1057;
        let (sn, cs) = phi.sin_cos();
        let (w, h) = (1.0 + (k % 7) as f64 * 0.31, 0.2 + (k % 5) as f64 * 0.77);
        let base: Vec<[f64; 2]> = if k % 2 == 0 {
            vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]
        } else {
            vec![
                [0.3, 0.0],
                [w, 0.0],
                [w + 0.3, 0.3],
                [w + 0.3, h],
                [w, h + 0.3],
                [0.3, h + 0.3],
                [0.0, h],
                [0.0, 0.3],
            ]
        };
        polys.push(
            base.iter()
                .map(|c| [0.1 + c[0] * cs - c[1] * sn, 0.7 + c[0] * sn + c[1] * cs])
                .collect(),
        );
    }
    for (n, seed) in [(50usize, 3u64), (120, 4), (300, 5), (600, 6)] {
        let v = random_convex_polygon(n, seed).unwrap();
        let m = v.len();
        polys.push(
            (0..m)
                .map(|k| {
                    let c = v[(k + m / 3) % m];
                    [c[0] * 0.1 + 0.3, c[1] * 0.7 - 0.1]
                })
                .collect(),
        );
    }
    let (mut strict, mut checked) = (0, 0);
    for v in &polys {
        // (a rounded polygon may come out non-convex or invalid: skipped)
        let Ok(p) = Polygon::new(v) else { continue };
        if !p.is_convex() {
            continue;
        }
        checked += 1;
        let s = strict_pairs(&p).unwrap();
        assert_eq!(s, brute_strict(&p), "n = {}", p.n());
        assert_eq!(literal_pairs_convex(&p).unwrap(), brute_literal(&p));
        strict += s.len();
    }
    assert!(strict > 100 && checked > 70, "{strict} {checked}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Random convex polygons of any size up to 300, scaled by a power of two in
    /// [2^-200, 2^200] or by an inexact decimal, translated, and with a rotated vertex order:
    /// the convex method's strict pairs equal the exact brute force.
    #[test]
    fn strict_pairs_equal_brute_force_randomised(
        n in 3usize..300,
        seed in 0u64..1_000_000,
        e in -200i32..200,
        decimal in proptest::bool::ANY,
        shift in -1e6f64..1e6,
        turn in 0usize..1000,
    ) {
        let v = random_convex_polygon(n, seed).unwrap();
        let s = if decimal { 0.1 } else { 2f64.powi(e) };
        let m = v.len();
        let w: Vec<[f64; 2]> = (0..m)
            .map(|k| {
                let c = v[(k + turn) % m];
                [c[0] * s + shift * s, c[1] * s - shift * s]
            })
            .collect();
        let Ok(p) = Polygon::new(&w) else { return Ok(()) };
        proptest::prop_assert_eq!(strict_pairs(&p).unwrap(), brute_strict(&p));
    }
}
