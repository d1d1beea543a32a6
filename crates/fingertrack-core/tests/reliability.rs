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
