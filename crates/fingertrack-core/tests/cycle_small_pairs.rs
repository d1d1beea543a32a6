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
