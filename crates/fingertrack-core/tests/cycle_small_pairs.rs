//! The strict pairs the verdict starts from (`pairing::strict_pairs`) on small polygons,
//! against `pairing_graph` with `BinarySearch` and `AllPairs` and against `wedge`'s exact
//! rule on every pair: lattice polygons with ties (parallel edges, right angles, degenerate
//! wedges), random convex polygons, and copies far from scale 1.

use fingertrack_core::pairing::{pairing_graph, strict_pairs, Method, PairingOptions, Rule};
use fingertrack_core::random::{random_convex_polygon, SplitMix64};
use fingertrack_core::Polygon;

fn polygons() -> Vec<Polygon> {
    let mut rng = SplitMix64::new(77);
    let mut out = Vec::new();
    while out.len() < 2500 {
        let g = 3 + rng.below(9) as i64;
        let k = 3 + rng.below(14) as usize;
        let c = (g - 1, g - 1); // the doubled centre of the grid
        let mut q: Vec<(i64, i64)> = (0..k)
            .map(|_| {
                (
                    2 * rng.below(g as u64) as i64,
                    2 * rng.below(g as u64) as i64,
                )
            })
            .filter(|&v| v != c)
            .collect();
        // a star-shaped ring around the centre (exact angle order); its hull when `hull`
        q.sort_by(|&a, &b| {
            let (a, b) = ((a.0 - c.0, a.1 - c.1), (b.0 - c.0, b.1 - c.1));
            let half = |v: (i64, i64)| v.1 < 0 || (v.1 == 0 && v.0 < 0);
            half(a).cmp(&half(b)).then((b.0 * a.1 - a.0 * b.1).cmp(&0))
        });
        q.dedup();
        if rng.coin() {
            q = hull(q);
        }
        let s = [1.0, 0.1, 1e-200, 3e250][rng.below(4) as usize];
        let v: Vec<[f64; 2]> = q
            .iter()
            .map(|&(x, y)| [x as f64 * s, y as f64 * s])
            .collect();
        if let Ok(p) = Polygon::new(&v) {
            out.push(p);
        }
    }
    for n in 3..=16 {
        for seed in 0..150 {
            out.push(Polygon::new(&random_convex_polygon(n, seed).unwrap()).unwrap());
        }
    }
    out
}

fn hull(pts: Vec<(i64, i64)>) -> Vec<(i64, i64)> {
    fingertrack_core::random::lattice_hull(&pts)
}

#[test]
fn strict_pairs_of_small_polygons_equal_every_method_and_the_exact_rule() {
    let (mut convex, mut total) = (0, 0);
    for p in polygons() {
        assert!(p.n() <= 16);
        let got = strict_pairs(&p).unwrap();
        let exact: Vec<(usize, usize)> = (0..p.n())
            .flat_map(|i| (i + 1..p.n()).map(move |j| (i, j)))
            .filter(|&(i, j)| {
                fingertrack_core::wedge::literal_pairable(&p, i, j)
                    && fingertrack_core::wedge::strict_pairable(&p, i, j)
            })
            .collect();
        assert_eq!(got, exact, "{:?}", p.vertices());
        let mut methods = vec![Method::AllPairs];
        if p.is_convex() {
            methods.push(Method::BinarySearch);
        }
        for method in methods {
            let opts = PairingOptions {
                rule: Rule::Strict,
                method,
                ..PairingOptions::default()
            };
            let g: Vec<(usize, usize)> = pairing_graph(&p, &opts)
                .unwrap()
                .iter()
                .map(|q| (q.i, q.j))
                .collect();
            assert_eq!(got, g, "{method:?} {:?}", p.vertices());
        }
        convex += usize::from(p.is_convex());
        total += got.len();
    }
    assert!(convex > 1500 && total > 8_000, "{convex} {total}");
}

/// The exact strict pairs by brute force: `wedge`'s exact rule on every pair.
fn exact_strict(p: &Polygon) -> Vec<(usize, usize)> {
    (0..p.n())
        .flat_map(|i| (i + 1..p.n()).map(move |j| (i, j)))
        .filter(|&(i, j)| fingertrack_core::wedge::strict_pairable(p, i, j))
        .collect()
}

/// `AllPairs` strict pairs of `pairing_graph`.
fn all_pairs_strict(p: &Polygon) -> Vec<(usize, usize)> {
    let opts = PairingOptions {
        rule: Rule::Strict,
        method: Method::AllPairs,
        ..PairingOptions::default()
    };
    pairing_graph(p, &opts)
        .unwrap()
        .iter()
        .map(|q| (q.i, q.j))
        .collect()
}

/// `2^e` exactly.
fn pow2(e: i32) -> f64 {
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// Small convex polygons that take the small path (convex, well scaled, n <= 24) with exact
/// ties: lattice hulls (right angles, parallel edges, theta exactly pi/2, projections that
/// touch at an endpoint), eight-gons with 45-degree cuts, SPEC 5's touching example,
/// optionally one coordinate one ulp off, all scaled by 2^e within the well-scaled range and
/// translated on the lattice; and random convex polygons (3..=24 edges) scaled the same way.
#[allow(clippy::too_many_arguments)]
fn adversarial(
    kind: u8,
    pts: &[(i64, i64)],
    cut: (i64, i64, i64),
    ulp: (usize, i8),
    e: i32,
    shift: (i64, i64),
    seed: u64,
    n: usize,
) -> Option<Polygon> {
    let q: Vec<(i64, i64)> = match kind {
        0 => fingertrack_core::random::lattice_hull(pts),
        1 => {
            // a w x h rectangle with corners cut by c (45-degree edges)
            let (w, h, c) = (cut.0 + 2 * cut.2 + 1, cut.1 + 2 * cut.2 + 1, cut.2);
            vec![
                (c, 0),
                (w - c, 0),
                (w, c),
                (w, h - c),
                (w - c, h),
                (c, h),
                (0, h - c),
                (0, c),
            ]
        }
        2 => vec![(0, 0), (1, 0), (2, 1), (1, 3)],
        _ => Vec::new(),
    };
    let s = pow2(e);
    let mut v: Vec<[f64; 2]> = if kind == 3 {
        random_convex_polygon(n, seed)
            .ok()?
            .iter()
            .map(|c| [c[0] * s, c[1] * s])
            .collect()
    } else {
        q.iter()
            .map(|&(x, y)| [(x + shift.0) as f64 * s, (y + shift.1) as f64 * s])
            .collect()
    };
    if ulp.1 != 0 && !v.is_empty() {
        let k = ulp.0 % (2 * v.len());
        let c = &mut v[k / 2][k % 2];
        *c = if ulp.1 > 0 {
            c.next_up()
        } else {
            c.next_down()
        };
    }
    Polygon::new(&v).ok()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(3000))]
    /// The small path (`strict_pairs` on small convex well-scaled polygons) equals
    /// `pairing_graph(.., AllPairs)` and `wedge`'s exact strict rule on every pair, on the
    /// adversarial families of [`adversarial`].
    #[test]
    fn small_path_equals_all_pairs_and_exact_rule(
        kind in 0u8..4,
        pts in proptest::collection::vec((0i64..9, 0i64..9), 3..16),
        cut in (0i64..4, 0i64..4, 1i64..4),
        ulp in (0usize..64, -1i8..=1),
        e in -290i32..=290,
        shift in (-(1i64 << 20)..(1i64 << 20), -(1i64 << 20)..(1i64 << 20)),
        seed in 0u64..1_000_000,
        n in 3usize..=24,
    ) {
        let shift = if seed % 2 == 0 { (0, 0) } else { shift };
        let Some(p) = adversarial(kind, &pts, cut, ulp, e, shift, seed, n) else { return Ok(()) };
        let got = strict_pairs(&p).unwrap();
        proptest::prop_assert_eq!(&got, &exact_strict(&p), "{:?}", p.vertices());
        proptest::prop_assert_eq!(&got, &all_pairs_strict(&p), "{:?}", p.vertices());
    }
}

/// The families of [`small_path_equals_all_pairs_and_exact_rule`] do take the small path
/// and do contain strict pairs and exact ties (so the property cannot hold vacuously).
#[test]
fn adversarial_families_take_the_small_path() {
    let mut rng = SplitMix64::new(5);
    let (mut small, mut strict, mut right) = (0, 0, 0);
    for k in 0..2000u64 {
        let pts: Vec<(i64, i64)> = (0..8)
            .map(|_| (rng.below(9) as i64, rng.below(9) as i64))
            .collect();
        let e = rng.below(581) as i32 - 290;
        let ulp = (rng.below(64) as usize, rng.below(3) as i8 - 1);
        let Some(p) = adversarial(
            (k % 4) as u8,
            &pts,
            (1, 2, 1 + (k % 3) as i64),
            ulp,
            e,
            (3, -7),
            k,
            3 + (k % 22) as usize,
        ) else {
            continue;
        };
        if p.is_convex() && p.is_well_scaled() && p.n() <= 24 {
            small += 1;
        }
        let s = exact_strict(&p);
        strict += s.len();
        // theta exactly pi/2 (a right angle between two edges): an exact tie of d_i . d_j
        let v = p.vertices();
        let m = v.len();
        for i in 0..m {
            for j in i + 1..m {
                let (a, b, c, d) = (&v[i], &v[(i + 1) % m], &v[j], &v[(j + 1) % m]);
                right += usize::from((b.x - a.x) * (d.x - c.x) + (b.y - a.y) * (d.y - c.y) == 0.0);
            }
        }
    }
    assert!(
        small > 1500 && strict > 3000 && right > 1000,
        "{small} {strict} {right}"
    );
}
